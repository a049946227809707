// The console's shell: sign-in, the navigation, and one page at a time chosen by the URL's
// hash (`#/sessions/ID`). Only ids go into the URL; the token stays in sessionStorage.

import * as api from "./api.js";
import { el, replace } from "./dom.js";
import * as sessions from "./sessions.js";
import * as runs from "./runs.js";
import * as domains from "./domains.js";
import * as datasets from "./datasets.js";
import * as experiments from "./experiments.js";

const pages = { sessions, runs, domains, datasets, experiments };
const main = document.getElementById("main");
let leave = null;

// Uncaught failures are shown on the page as well as in the browser's console.
window.addEventListener("unhandledrejection", (event) => {
  banner(event.reason?.message || String(event.reason));
});

function banner(message) {
  const node = el("p", { class: "banner error", role: "alert" }, message);
  main.prepend(node);
}

function signIn(message) {
  const input = el("input", { type: "password", id: "token", name: "token", autocomplete: "off", required: true, "aria-label": "bearer token" });
  const status = el("p", { class: "error", role: "alert" }, message || "");
  const form = el(
    "form",
    { id: "sign-in", class: "card" },
    el("h1", {}, "Sign in"),
    el("p", {}, "Paste a bearer token (", el("code", {}, "pomdp-coder admin create-user NAME"), " prints one). It is kept in this tab's session storage only."),
    input,
    el("button", { type: "submit" }, "Sign in"),
    status,
  );
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    api.setToken(input.value.trim());
    try {
      await api.get("/v1/domains");
      route();
    } catch (error) {
      api.setToken(null);
      status.textContent = error.status === 401 ? "That token is unknown or revoked." : error.message;
    }
  });
  replace(main, form);
  input.focus();
}

async function route() {
  if (leave) {
    leave();
    leave = null;
  }
  const signedIn = Boolean(api.token());
  document.getElementById("sign-out").hidden = !signedIn;
  document.getElementById("who").textContent = signedIn ? "signed in" : api.local ? "local mode" : "";
  if (!signedIn && !api.local) return signIn();
  const [, name, ...rest] = (location.hash || "#/sessions").slice(1).split("/");
  const page = pages[name] || sessions;
  for (const link of document.querySelectorAll("#nav a")) {
    link.toggleAttribute("aria-current", link.dataset.page === (pages[name] ? name : "sessions"));
  }
  replace(main, el("p", { class: "muted" }, "Loading…"));
  const controller = new AbortController();
  leave = () => controller.abort();
  try {
    await page.render(main, rest.map(decodeURIComponent), controller.signal);
  } catch (error) {
    if (error.name === "AbortError") return;
    if (error.status === 401) {
      api.setToken(null);
      return signIn("The token was refused; sign in again.");
    }
    replace(main, el("p", { class: "banner error", role: "alert" }, error.message));
  }
}

document.getElementById("sign-out").addEventListener("click", () => {
  api.setToken(null);
  route();
});
window.addEventListener("hashchange", route);
route();
