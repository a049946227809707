// Experiments: the list, a form that starts one (domains, methods, seeds, episodes, proposer;
// the methods offered are the OpenAPI document's `Method` names), and an experiment's page: progress per cell (kept live from its
// server-sent events), the results figure and the report with its tables. The figure is fetched
// with the token and shown from a blob (an <img> cannot send the Authorization header; an SVG
// in an <img> runs no script); the report is shown as text.

import * as api from "./api.js";
import { el, field, replace, showError } from "./dom.js";

const TERMINAL = new Set(["succeeded", "failed", "cancelled", "budget_exhausted"]);

export async function render(main, [id], signal) {
  if (id) return experimentPage(main, id, signal);
  const [list, domains, document_] = await Promise.all([api.get("/v1/experiments", { signal }), api.get("/v1/domains", { signal }), api.get("/v1/openapi.json", { signal })]);
  replace(
    main,
    el("h1", {}, "Experiments"),
    startForm(domains.domains, document_.components?.schemas?.Method?.enum || []),
    el(
      "table",
      { id: "experiments" },
      el("thead", {}, el("tr", {}, ["experiment", "grid", "state", "cells", "episodes", "proposer", "created"].map((h) => el("th", {}, h)))),
      el(
        "tbody",
        {},
        list.experiments.length
          ? list.experiments.map((x) =>
              el(
                "tr",
                { dataset: { experiment: x.id } },
                el("td", {}, el("a", { href: `#/experiments/${encodeURIComponent(x.id)}` }, x.id.slice(0, 8))),
                el("td", {}, x.grid.map((g) => `${g.domain}: ${g.methods.join(", ")}`).join("; ")),
                el("td", {}, x.state),
                el("td", {}, `${x.cells_done} / ${x.cells_total}`),
                el("td", {}, `${x.episodes_done} / ${x.episodes_total}`),
                el("td", {}, x.proposer_label),
                el("td", {}, x.created_at),
              ),
            )
          : el("tr", {}, el("td", { colspan: 7, class: "muted" }, "No experiments yet.")),
      ),
    ),
  );
}

/** A group of checkboxes named `name`, one per value, `checked` ticked. */
function checkboxes(name, legend, values, checked) {
  return el(
    "fieldset",
    { class: "choices field", id: `experiment-${name}` },
    el("legend", { class: "label" }, legend),
    values.map((v) => el("label", { class: "choice" }, el("input", { type: "checkbox", name, value: v, checked: checked.includes(v) }), ` ${v}`)),
    // Where an error the API names this field for is shown (see `showError`).
    el("span", { class: "field-error", role: "alert", dataset: { errorFor: name } }),
  );
}

function startForm(domains, methods) {
  const domainBox = checkboxes("domains", "Domains", domains.map((d) => d.name), []);
  const methodBox = checkboxes("methods", "Methods", methods, ["oracle", "random"]);
  const seeds = el("input", { type: "number", id: "experiment-seeds", name: "seeds", min: 0, value: 1 });
  const episodes = el("input", { type: "number", id: "experiment-episodes", name: "episodes", min: 0, value: 2 });
  const proposer = el("select", { id: "experiment-proposer", name: "proposer" }, el("option", { value: "" }, "none (LLM-free methods only)"), el("option", { value: "openai" }, "openai (the server's LLM)"));
  const status = el("p", { class: "error", role: "alert", id: "experiment-error" });
  const form = el(
    "form",
    { id: "new-experiment", class: "card" },
    el("h2", {}, "Start an experiment"),
    el("p", { class: "muted" }, "Every chosen method on every chosen domain, for each learning seed, each seed's episodes (", el("code", {}, "POST /v1/experiments"), "; ", el("code", {}, "pomdp-coder experiment"), " on the command line)."),
    domainBox,
    methodBox,
    field("Learning seeds", seeds, "seeds"),
    field("Episodes per seed", episodes, "episodes"),
    field("Proposer", proposer, "proposer"),
    el("button", { type: "submit", id: "start-experiment" }, "Start"),
    status,
  );
  const ticked = (box) => [...box.querySelectorAll("input:checked")].map((i) => i.value);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const body = { domains: ticked(domainBox), methods: ticked(methodBox), seeds: Number(seeds.value), episodes: Number(episodes.value) };
    if (proposer.value) body.proposer = proposer.value;
    try {
      const created = await api.post("/v1/experiments", body);
      location.hash = `#/experiments/${encodeURIComponent(created.id)}`;
    } catch (error) {
      showError(form, error, status);
    }
  });
  return form;
}

async function text(path, signal) {
  const response = await fetch(path, { headers: api.token() ? { authorization: `Bearer ${api.token()}` } : {}, signal });
  if (!response.ok) throw new api.ApiError(response.status, await response.json().catch(() => null));
  return response;
}

async function experimentPage(main, id, signal) {
  const path = `/v1/experiments/${encodeURIComponent(id)}`;
  const header = el("p", { id: "experiment-summary" });
  const progress = el("progress", { id: "experiment-progress", max: 1, value: 0 });
  const cells = el("tbody", {});
  const results = el("section", { id: "experiment-results" });
  let figureUrl = null;
  signal.addEventListener("abort", () => figureUrl && URL.revokeObjectURL(figureUrl));

  const refresh = async () => {
    const x = await api.get(path, { signal });
    replace(header, `${x.proposer_label} · ${x.seeds} seeds × ${x.episodes} episodes · `, el("strong", { id: "experiment-state" }, x.state), ` · ${x.cells_done} of ${x.cells_total} cells, ${x.episodes_done} of ${x.episodes_total} episodes`, x.error ? ` · ${x.error}` : "");
    progress.max = Math.max(1, x.episodes_total);
    progress.value = x.episodes_done;
    replace(
      cells,
      x.cells.map((c) =>
        el("tr", { class: `cell-${c.state}` }, el("td", {}, c.domain), el("td", {}, c.method), el("td", {}, String(c.seed)), el("td", {}, c.state), el("td", {}, `${c.episodes_done} / ${c.episodes}`), el("td", {}, c.error || "")),
      ),
    );
    if (x.state === "succeeded" && !figureUrl) {
      const [figure, report] = await Promise.all([text(`${path}/figure.svg`, signal), text(`${path}/report.md`, signal)]);
      figureUrl = URL.createObjectURL(new Blob([await figure.text()], { type: "image/svg+xml" }));
      replace(
        results,
        el("h2", {}, "Results"),
        el("img", { id: "experiment-figure", src: figureUrl, alt: "the results figure: return per method and domain" }),
        el("h2", {}, "Report"),
        el("pre", { id: "experiment-report", class: "prose" }, await report.text()),
      );
    }
    return x;
  };

  replace(
    main,
    el("p", {}, el("a", { href: "#/experiments" }, "← Experiments")),
    el("h1", {}, `Experiment ${id.slice(0, 8)}`),
    header,
    progress,
    el("table", { id: "cells" }, el("thead", {}, el("tr", {}, ["domain", "method", "seed", "state", "episodes", "error"].map((h) => el("th", {}, h)))), cells),
    results,
  );
  const first = await refresh();
  if (!TERMINAL.has(first.state)) {
    let timer = null;
    const poke = () => {
      if (timer) return;
      timer = setTimeout(() => {
        timer = null;
        if (!signal.aborted) refresh().catch(() => {});
      }, 250);
    };
    api
      .events(`${path}/events`, poke, signal)
      .then(() => !signal.aborted && refresh())
      .catch(() => {});
  }
}
