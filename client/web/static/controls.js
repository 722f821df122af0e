// Commands to sleigh-web (POST /api/NAME, JSON) and the line that shows their answers: every
// rejection with its typed error code and the server's message, as the server sent it.

const errorLine = () => document.getElementById('error');
let answers = 0;  // numbers each answer shown (data-seq), so a reader can tell a new one from the last

function show(className, code, text) {
  const e = errorLine();
  e.className = className;
  e.dataset.code = code;
  e.dataset.seq = String(++answers);
  e.textContent = text;
}

export function showRejected(what, answer) {
  show('rejected', answer.code, `${what} rejected: ${answer.code}: ${answer.message}` + (answer.sent ? '' : ' (not sent)'));
}

function showOk(what, answer) {
  const extra = answer.id !== undefined ? ` ${answer.id}` : answer.tick !== undefined ? ` (tick ${answer.tick})` : '';
  show('ok', 'OK', `${what}: ok${extra}`);
}

// Sends one command; resolves to the answer ({ok: true, ..} or {ok: false, code, message}).
export async function command(name, body = {}) {
  let answer;
  try {
    const r = await fetch(`/api/${name}`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(body),
    });
    answer = await r.json();
  } catch (err) {
    answer = { ok: false, code: 'UNREACHABLE', message: `sleigh-web did not answer (${err})`, sent: false };
  }
  if (answer.ok) showOk(name, answer); else showRejected(name, answer);
  return answer;
}

// A number field: its value, or undefined when empty (the server keeps its own).
export function numberOf(input) {
  const v = input.value.trim();
  return v === '' ? undefined : Number(v);
}
