// Domains: the list, a domain's page (description, goal, actions, `api.rs` highlighted by Prism,
// hyperparameters), and registering a domain of one's own from its files, with each error
// shown next to the field the API names.

import * as api from "./api.js";
import { el, field, replace, show, showError } from "./dom.js";

/**
 * Rust source highlighted by Prism (vendored, `vendor/`), drawn from its token tree with text
 * nodes and classed spans only: Prism's own HTML output is never used, so the source (untrusted)
 * never becomes markup. Without Prism the source shows plain.
 */
export function highlight(source, attrs = {}) {
  const prism = globalThis.Prism;
  const grammar = prism?.languages?.rust;
  const classes = ["source", "rust", attrs.class].filter(Boolean).join(" ");
  if (!grammar) return el("pre", { ...attrs, class: classes }, source);
  const draw = (token) => {
    if (typeof token === "string") return token;
    if (Array.isArray(token)) return token.map(draw);
    const alias = Array.isArray(token.alias) ? token.alias : token.alias ? [token.alias] : [];
    return el("span", { class: ["token", token.type, ...alias].join(" ") }, draw(token.content));
  };
  return el("pre", { ...attrs, class: classes }, draw(prism.tokenize(source, grammar)));
}

export async function render(main, [name], signal) {
  if (name) return domainPage(main, name, signal);
  const list = await api.get("/v1/domains", { signal });
  replace(
    main,
    el("h1", {}, "Domains"),
    el(
      "table",
      { id: "domains" },
      el("thead", {}, el("tr", {}, ["domain", "kinds", "actions", "owner", "description"].map((h) => el("th", {}, h)))),
      el(
        "tbody",
        {},
        list.domains.map((d) =>
          el(
            "tr",
            {},
            el("td", {}, el("a", { href: `#/domains/${encodeURIComponent(d.name)}` }, d.name)),
            el("td", {}, d.kinds.join(", ")),
            el("td", {}, String(d.actions.length)),
            el("td", {}, d.builtin ? "built in" : "yours"),
            el("td", { class: "description" }, d.description.length > 160 ? d.description.slice(0, 157) + "…" : d.description),
          ),
        ),
      ),
    ),
    registerForm(),
  );
}

function registerForm() {
  const area = (name, rows, placeholder) => el("textarea", { name, id: `register-${name}`, rows, spellcheck: "false", placeholder });
  const toml = area("domain_toml", 8, 'name = "my-domain"\n…');
  const apiRs = area("api", 10, "pub struct State { … }");
  const oracle = area("oracle", 10, "fn initial_func(rng: &mut Rng) -> State { … } (optional)");
  const expert = area("expert", 4, "fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action { … } (optional)");
  const status = el("p", { class: "error", role: "alert", id: "register-error" });
  const form = el(
    "form",
    { id: "register", class: "card" },
    el("h2", {}, "Register a domain"),
    el("p", { class: "muted" }, "The files of a domain folder. Both sources are validated and built as untrusted code; only you see the domain."),
    field("domain.toml", toml, "domain_toml"),
    field("api.rs", apiRs, "api"),
    field("oracle.rs", oracle, "oracle"),
    field("expert.rs", expert, "expert"),
    el("button", { type: "submit", id: "register-submit" }, "Register"),
    status,
  );
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const body = { domain_toml: toml.value, api: apiRs.value };
    if (oracle.value.trim()) body.oracle = oracle.value;
    if (expert.value.trim()) body.expert = expert.value;
    const button = form.querySelector("button");
    button.disabled = true;
    status.textContent = "Building…";
    try {
      const domain = await api.post("/v1/domains", body);
      location.hash = `#/domains/${encodeURIComponent(domain.name)}`;
    } catch (error) {
      showError(form, error, status);
      if (status.textContent === "Building…") status.textContent = "";
    } finally {
      button.disabled = false;
    }
  });
  return form;
}

async function domainPage(main, name, signal) {
  const d = await api.get(`/v1/domains/${encodeURIComponent(name)}`, { signal });
  const settings = { discount: d.discount, max_steps: d.max_steps, kinds: d.kinds, default_planner: d.default_planner, planner: d.planner, planner_paper: d.planner_paper, samples_per_condition: d.samples_per_condition, demos: d.demos };
  replace(
    main,
    el("p", {}, el("a", { href: "#/domains" }, "← Domains")),
    el("h1", {}, d.name),
    el("p", { class: "muted" }, d.builtin ? "built in" : "yours", d.has_oracle ? " · has an oracle" : " · no oracle", d.has_expert ? " · has an expert" : ""),
    el("h2", {}, "Description"),
    el("p", { id: "domain-description", class: "prose" }, d.description),
    el("h2", {}, "Goal"),
    el("p", { id: "domain-goal", class: "prose" }, d.goal),
    el("h2", {}, "Actions"),
    el("ol", { start: 0, id: "domain-actions" }, d.actions.map((a) => el("li", {}, el("code", {}, show(a))))),
    el("h2", {}, "api.rs"),
    d.api ? highlight(d.api, { id: "domain-api" }) : el("p", { class: "muted" }, "No api.rs."),
    el("h2", {}, "Hyperparameters"),
    el("pre", { id: "domain-settings" }, JSON.stringify(settings, null, 2)),
  );
}
