#!/usr/bin/env bash
# Installs what the browser test drives Chromium with: playwright-core from the npm registry, at
# the version pinned in package-lock.json, into tests/web/node_modules (git-ignored). Debian's
# chromium and nodejs come from docker/setup.sh; this downloads no browser. Idempotent: with the
# pinned version already installed it changes nothing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
# Debian 12's nodejs comes without npm (its own package); a nodejs from elsewhere (nodesource)
# bundles it and conflicts with Debian's, so npm is asked for only when the command is missing.
if ! command -v npm >/dev/null; then
  echo "tests/web: installing Debian's npm"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends npm
fi
want="$(node -p "require('./package-lock.json').packages['node_modules/playwright-core'].version")"
have="$(node -p "try { require('./node_modules/playwright-core/package.json').version } catch { '' }")"
if [ "$have" = "$want" ]; then
  echo "tests/web: playwright-core $have present"
  exit 0
fi
echo "tests/web: installing playwright-core $want (npm ci)"
PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
