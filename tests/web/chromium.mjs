// Debian's Chromium, headless, driven by playwright-core (npm; `npx playwright install` fetches
// browsers from outside and cannot run here). The flags that work on these machines as root; a
// fresh profile each time, removed on close. Every page it opens is on loopback.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const CHROMIUM = process.env.SLEIGH_CHROMIUM || '/usr/bin/chromium';

export async function launch({ width = 1280, height = 800 } = {}) {
  if (!fs.existsSync(CHROMIUM)) throw new Error(`${CHROMIUM} is missing: run bash docker/setup.sh (Debian's chromium)`);
  const { chromium } = await import('playwright-core').catch((e) => {
    throw new Error(`playwright-core is missing (${e.code}): run bash tests/web/setup.sh`);
  });
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'sleigh-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width, height },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const close = async () => {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  };
  return { context, page: context.pages()[0] || (await context.newPage()), close };
}
