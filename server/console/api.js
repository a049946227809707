// The public /v1 API: the bearer token comes from sessionStorage and goes only into the
// Authorization header, never into a URL or a log.

const TOKEN_KEY = "pomdp-coder-token";

export const local = document.querySelector('meta[name="pomdp-coder-local"]')?.content === "true";

export function token() {
  return sessionStorage.getItem(TOKEN_KEY);
}

export function setToken(value) {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

/** An error answer: `{code, message, field}` and the status. */
export class ApiError extends Error {
  constructor(status, body) {
    super(body?.message || `HTTP ${status}`);
    this.status = status;
    this.code = body?.code || "http_error";
    this.field = body?.field || null;
  }
}

function headers(extra) {
  const h = { accept: "application/json", ...extra };
  const t = token();
  if (t) h.authorization = `Bearer ${t}`;
  return h;
}

/** Calls the API; resolves to the JSON body, rejects with an ApiError. */
export async function call(method, path, body, options = {}) {
  const init = { method, headers: headers(body === undefined ? {} : { "content-type": "application/json" }), signal: options.signal };
  if (body !== undefined) init.body = JSON.stringify(body);
  const response = await fetch(path, init);
  if (response.status === 204) return null;
  const text = await response.text();
  let value = null;
  try {
    value = text ? JSON.parse(text) : null;
  } catch {
    value = { message: text };
  }
  if (!response.ok) throw new ApiError(response.status, value);
  return value;
}

export const get = (path, options) => call("GET", path, undefined, options);
export const post = (path, body, options) => call("POST", path, body === undefined ? {} : body, options);

/**
 * Server-sent events over fetch (EventSource cannot send the Authorization header): calls
 * `onEvent(name, data)` for each event until the stream ends or `signal` aborts.
 */
export async function events(path, onEvent, signal) {
  const response = await fetch(path, { headers: headers({ accept: "text/event-stream" }), signal });
  if (!response.ok) throw new ApiError(response.status, await response.json().catch(() => null));
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      let name = "message";
      const data = [];
      for (const line of block.split("\n")) {
        if (line.startsWith("event:")) name = line.slice(6).trim();
        else if (line.startsWith("data:")) data.push(line.slice(5).replace(/^ /, ""));
      }
      let parsed = null;
      try {
        parsed = JSON.parse(data.join("\n"));
      } catch {
        parsed = data.join("\n");
      }
      onEvent(name, parsed);
    }
  }
}
