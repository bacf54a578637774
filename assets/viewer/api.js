// Talking to Eyrie from the viewer's pages: the bearer token (kept in this tab's
// sessionStorage) and JSON or SVG reads that tell a missing or wrong token apart.

const KEY = 'eyrie.token';

/** The token of this tab, or null. */
export function token() {
  return sessionStorage.getItem(KEY);
}

/** Raised when the server answers 401: the page asks for the token. */
export class NeedToken extends Error {}

async function read(path) {
  const headers = {};
  const t = token();
  if (t) headers.Authorization = `Bearer ${t}`;
  const answer = await fetch(path, { headers });
  if (answer.status === 401) throw new NeedToken(t ? 'the token was refused' : 'this server needs a token');
  return answer;
}

/** GET `path` as JSON; a non-2xx answer throws an Error with the server's message. */
export async function getJson(path) {
  const answer = await read(path);
  const body = await answer.json().catch(() => null);
  if (!answer.ok) {
    const message = body && body.error ? `${body.error.code}: ${body.error.message}` : `HTTP ${answer.status}`;
    throw new Error(message);
  }
  return body;
}

/** GET `path` as a blob URL (figures), so that an <img> shows what was read with the token. */
export async function getBlobUrl(path) {
  const answer = await read(path);
  if (!answer.ok) throw new Error(`HTTP ${answer.status}`);
  return URL.createObjectURL(await answer.blob());
}

/**
 * Shows the token prompt (`#token-prompt`) and resolves once a token was entered; `reason`
 * says why it is asked for.
 */
export function askToken(reason) {
  const prompt = document.getElementById('token-prompt');
  const form = document.getElementById('token-form');
  const input = document.getElementById('token-input');
  document.getElementById('token-reason').textContent = reason;
  prompt.hidden = false;
  input.focus();
  return new Promise((resolve) => {
    form.addEventListener('submit', function once(event) {
      event.preventDefault();
      const value = input.value.trim();
      if (!value) return;
      sessionStorage.setItem(KEY, value);
      input.value = '';
      prompt.hidden = true;
      form.removeEventListener('submit', once);
      resolve();
    });
  });
}

/** Reads `load()` until it passes, asking for the token whenever the server answers 401. */
export async function withToken(load) {
  for (;;) {
    try {
      return await load();
    } catch (e) {
      if (!(e instanceof NeedToken)) throw e;
      await askToken(e.message);
    }
  }
}

/** An element `tag` with `text` and attributes `attrs`. */
export function el(tag, attrs = {}, text = '') {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text) node.textContent = text;
  return node;
}
