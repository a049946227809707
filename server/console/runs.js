// Learning runs: the list (state and coverage per kind, kept live from each unfinished run's
// server-sent events), a form that starts one, and a run's page: its trees, one per kind, and
// the chosen node's source with a diff against its parent, its diagnostics, counterexamples
// and LLM exchanges.

import * as api from "./api.js";
import { el, field, replace, show, showError, percent } from "./dom.js";
import { drawTree } from "./tree.js";
import { diffView } from "./diff.js";
import { highlight } from "./domains.js";

const TERMINAL = new Set(["succeeded", "failed", "cancelled", "budget_exhausted"]);

// States a run resumes from: its token budget spent, or a failure.
const RESUMABLE = new Set(["budget_exhausted", "failed"]);

// Resume a stopped run, with a new token budget if one is given.
function resumeForm(run, resumed) {
  const maxTokens = el("input", { id: "resume-max-tokens", name: "max_tokens", type: "number", min: 1, placeholder: run.settings.max_tokens ? `more than ${run.usage.tokens}` : "unchanged" });
  const status = el("p", { class: "error", role: "alert" });
  const form = el("form", { id: "resume-run", class: "card" }, field("New token budget", maxTokens, "max_tokens"), el("button", { type: "submit" }, "Resume"), status);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const body = maxTokens.value === "" ? {} : { max_tokens: Number(maxTokens.value) };
    try {
      await api.post(`/v1/learning-runs/${encodeURIComponent(run.id)}/resume`, body);
      await resumed();
    } catch (error) {
      showError(form, error, status);
    }
  });
  return form;
}

// A run's tokens (prompt + completion), its cost at the server's prices, its budget.
function usageText(run) {
  const u = run.usage;
  if (!u) return "";
  const cost = u.cost === null || u.cost === undefined ? "" : ` ≈ ${u.cost.toFixed(4)}`;
  const budget = run.settings.max_tokens ? ` of ${run.settings.max_tokens}` : "";
  const parallel = run.settings.parallel > 1 ? ` · ${run.settings.parallel} in flight per kind` : "";
  return `${u.tokens}${budget} tokens (${u.prompt_tokens} prompt, ${u.completion_tokens} completion)${cost}${parallel}`;
}

/** Follows a run's events, calling `changed()` (at most every 250 ms) while it runs. */
function follow(id, signal, changed) {
  let timer = null;
  const poke = () => {
    if (timer) return;
    timer = setTimeout(() => {
      timer = null;
      if (!signal.aborted) refresh();
    }, 250);
  };
  // Leaving the page aborts the signal, and with it any refresh in flight: that rejection is
  // expected, any other is a real error and stays unhandled (so it shows in the console).
  const refresh = () =>
    Promise.resolve()
      .then(changed)
      .catch((error) => {
        if (!signal.aborted) throw error;
      });
  api
    .events(`/v1/learning-runs/${encodeURIComponent(id)}/events`, poke, signal)
    .then(() => !signal.aborted && refresh())
    .catch(() => {});
}

function kindsCell(run) {
  return el(
    "ul",
    { class: "kinds" },
    Object.entries(run.kinds).map(([kind, k]) =>
      el("li", { dataset: { kind } }, `${kind}: `, el("span", { class: "kind-coverage" }, percent(k.coverage)), ` · ${k.nodes} nodes · ${k.state}`),
    ),
  );
}

function runRow(run) {
  return el(
    "tr",
    { dataset: { run: run.id } },
    el("td", {}, el("a", { href: `#/runs/${encodeURIComponent(run.id)}` }, run.id.slice(0, 8))),
    el("td", {}, run.domain),
    el("td", {}, run.proposer_label),
    el("td", { class: "run-state" }, run.state),
    el("td", {}, kindsCell(run)),
    el("td", {}, run.created_at),
  );
}

export async function render(main, [id], signal) {
  if (id) return runPage(main, id, signal);
  const [list, datasets] = await Promise.all([api.get("/v1/learning-runs", { signal }), api.get("/v1/datasets", { signal })]);
  const body = el("tbody", {}, list.runs.length ? list.runs.map(runRow) : el("tr", {}, el("td", { colspan: 6, class: "muted" }, "No learning runs yet.")));
  for (const run of list.runs) {
    if (TERMINAL.has(run.state)) continue;
    follow(run.id, signal, async () => {
      const fresh = await api.get(`/v1/learning-runs/${encodeURIComponent(run.id)}`, { signal });
      body.querySelector(`tr[data-run="${CSS.escape(run.id)}"]`)?.replaceWith(runRow(fresh));
    });
  }
  const dataset = el("select", { id: "run-dataset", name: "dataset_id" }, datasets.datasets.map((d) => el("option", { value: d.id }, `${d.name} (${d.domain}, ${d.episodes} episodes)`)));
  const kinds = el("input", { id: "run-kinds", name: "kinds", placeholder: "the domain's kinds, e.g. observation, reward" });
  const proposer = el("select", { id: "run-proposer", name: "proposer" }, el("option", { value: "openai" }, "openai (the server's LLM)"), el("option", { value: "tabular" }, "tabular (the lookup-table baseline)"));
  const budget = el("input", { id: "run-budget", name: "budget", type: "number", min: 0, value: 25 });
  const parallel = el("input", { id: "run-parallel", name: "parallel", type: "number", min: 1, max: 64, value: 1 });
  const maxTokens = el("input", { id: "run-max-tokens", name: "max_tokens", type: "number", min: 1, placeholder: "no limit" });
  const status = el("p", { class: "error", role: "alert" });
  const form = el(
    "form",
    { id: "new-run", class: "card" },
    el("h2", {}, "Start a run"),
    field("Dataset", dataset, "dataset_id"),
    field("Kinds", kinds, "kinds"),
    field("Proposer", proposer, "proposer"),
    field("Budget (refinements per kind)", budget, "budget"),
    field("Candidates in flight per kind", parallel, "parallel"),
    field("Token budget (prompt + completion)", maxTokens, "max_tokens"),
    el("button", { type: "submit" }, "Start"),
    status,
  );
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const request = { dataset_id: dataset.value, proposer: proposer.value, budget: Number(budget.value), parallel: Number(parallel.value) };
    if (maxTokens.value !== "") request.max_tokens = Number(maxTokens.value);
    const names = kinds.value.split(/[\s,]+/).filter(Boolean);
    if (names.length) request.kinds = names;
    try {
      const run = await api.post("/v1/learning-runs", request);
      location.hash = `#/runs/${encodeURIComponent(run.id)}`;
    } catch (error) {
      showError(form, error, status);
    }
  });
  replace(
    main,
    el("h1", {}, "Learning runs"),
    form,
    el(
      "table",
      { id: "runs" },
      el("thead", {}, el("tr", {}, ["run", "domain", "proposer", "state", "kinds", "created"].map((h) => el("th", {}, h)))),
      body,
    ),
  );
}

async function runPage(main, id, signal) {
  performance.clearMarks();
  performance.clearMeasures();
  performance.mark("console:run-page");
  const path = `/v1/learning-runs/${encodeURIComponent(id)}`;
  const header = el("div", { id: "run-summary" });
  const trees = el("section", { id: "trees" });
  const detail = el("section", { id: "node-detail", "aria-live": "polite" }, el("p", { class: "muted" }, "Choose a node to see its program."));
  let selected = null;
  let nodes = [];
  let run = null;

  const choose = async (node) => {
    selected = { kind: node.kind, sequence: node.sequence };
    for (const g of trees.querySelectorAll(".node")) g.classList.toggle("selected", g.closest("[data-kind]").dataset.kind === node.kind && Number(g.dataset.sequence) === node.sequence);
    const parent = nodes.find((n) => n.kind === node.kind && n.sequence === node.parent);
    const exchanges = (await api.get(`${path}/exchanges`, { signal })).exchanges.filter((x) => x.kind === node.kind && x.sequence === node.sequence);
    replace(detail, nodeDetail(node, parent, exchanges));
  };

  let first = true;
  const refresh = async () => {
    [run, { nodes }] = await Promise.all([api.get(path, { signal }), api.get(`${path}/nodes`, { signal })]);
    if (first) performance.mark("console:run-fetched");
    // A live update redraws the trees: the node that has the keyboard's focus keeps it.
    const active = document.activeElement;
    const focused = active && trees.contains(active) && active.dataset && active.dataset.sequence !== undefined ? { kind: active.closest("[data-kind]").dataset.kind, sequence: active.dataset.sequence } : null;
    replace(
      header,
      el("p", {}, `${run.domain} · ${run.proposer_label} · dataset ${run.dataset_id.slice(0, 8)} (${run.episodes} episodes) · `, el("strong", { id: "run-state" }, run.state), run.error ? ` · ${run.error}` : ""),
      el("p", { id: "run-usage" }, usageText(run)),
      RESUMABLE.has(run.state) ? resumeForm(run, () => refresh().then(() => follow(id, signal, () => refresh().catch(() => {})))) : null,
      run.model_set_id ? el("p", {}, `Model set ${run.model_set_id.slice(0, 8)}: `, el("a", { href: "#/sessions" }, "plan with it from Sessions")) : null,
      kindsCell(run),
    );
    replace(
      trees,
      Object.entries(run.kinds).map(([kind, summary]) => {
        const own = nodes.filter((n) => n.kind === kind);
        return el(
          "figure",
          { class: "tree-figure", dataset: { kind } },
          el("figcaption", {}, `${kind}: ${own.length} nodes, best ${summary.best_node ?? "–"} (${scoreName(kind)} ${percent(summary.coverage)})`),
          own.length ? drawTree(own, summary.best_node, choose) : el("p", { class: "muted" }, "No nodes yet."),
        );
      }),
      el("p", { class: "legend" }, "Colour: coverage (red 0% to green 100%). Ring: the best node. Cross: a failed candidate, its outcome below."),
    );
    if (focused) trees.querySelector(`[data-kind="${CSS.escape(focused.kind)}"] .node[data-sequence="${CSS.escape(focused.sequence)}"]`)?.focus();
    if (first) {
      // The browser's own timing of the first draw (read by the tests, reported in the README).
      first = false;
      performance.measure("console:run-fetch", "console:run-page", "console:run-fetched");
      performance.measure("console:run-draw", "console:run-fetched");
      // Until the frame after the one that lays the tree out and paints it.
      requestAnimationFrame(() => setTimeout(() => performance.measure("console:run-paint", "console:run-fetched")));
    }
    if (selected) {
      const again = nodes.find((n) => n.kind === selected.kind && n.sequence === selected.sequence);
      if (again) for (const g of trees.querySelectorAll(`[data-kind="${CSS.escape(again.kind)}"] .node[data-sequence="${again.sequence}"]`)) g.classList.add("selected");
    }
  };

  replace(main, el("p", {}, el("a", { href: "#/runs" }, "← Learning runs")), el("h1", {}, `Run ${id.slice(0, 8)}`), header, el("div", { class: "columns" }, trees, detail));
  await refresh();
  if (!TERMINAL.has(run.state)) follow(id, signal, () => refresh().catch(() => {}));
}

function nodeDetail(node, parent, exchanges) {
  const mean = node.alpha / (node.alpha + node.beta);
  return [
    el("h2", {}, `${node.kind} node ${node.sequence}`),
    el(
      "p",
      {},
      `outcome `,
      el("strong", { class: "outcome" }, node.outcome),
      ` · ${scoreName(node.kind)} ${percent(node.coverage)} (train ${percent(node.train_coverage)}, test ${percent(node.test_coverage)}) · Beta(${node.alpha.toFixed(2)}, ${node.beta.toFixed(2)}), mean ${mean.toFixed(3)}`,
      node.parent != null ? ` · refines node ${node.parent}` : " · a fresh proposal",
      node.carried ? " · carried from the continued run" : "",
    ),
    node.explanation ? [el("h3", {}, "Explanation"), el("pre", { class: "explanation" }, node.explanation)] : null,
    el("h3", {}, "Source"),
    node.source == null ? el("p", { class: "muted" }, "The reply had no program.") : highlight(node.source),
    parent && parent.source != null && node.source != null ? [el("h3", {}, `Diff against node ${parent.sequence}`), diffView(parent.source, node.source)] : null,
    node.diagnostics ? [el("h3", {}, "Diagnostics"), el("pre", { class: "diagnostics" }, node.diagnostics)] : null,
    node.reading.length ? [el("h3", {}, "Reading the reply"), el("ul", {}, node.reading.map((c) => el("li", {}, `${c.action} ${c.item} (line ${c.line}): ${c.reason}`)))] : null,
    parent
      ? el(
          "section",
          { id: "refined-from" },
          el("h3", {}, `The counterexamples of node ${parent.sequence} it was asked to fix (${parent.counterexamples.length})`),
          counterexamples(parent.counterexamples),
        )
      : null,
    el("h3", {}, `Its own counterexamples (${node.counterexamples.length})`),
    el("div", { id: "own-counterexamples" }, counterexamples(node.counterexamples)),
    el("h3", {}, `LLM exchanges (${exchanges.length})`),
    exchanges.map((x) =>
      el(
        "details",
        { class: "exchange" },
        el("summary", {}, `attempt ${x.attempt}: ${x.purpose} · ${x.proposer} ${x.model} · ${x.latency_ms} ms${x.error ? ` · failed: ${x.error}` : ""}`),
        x.prompt.map((m) => [el("h4", {}, m.role), el("pre", { class: "prompt" }, m.content)]),
        el("h4", {}, "reply"),
        el("pre", { class: "reply" }, x.response ?? "(none)"),
      ),
    ),
  ];
}

/** Counterexamples as a table: condition, the real outcomes, the model's with probabilities. */
function counterexamples(list) {
  return list.length
      ? el(
          "table",
          { class: "counterexamples" },
          el("thead", {}, el("tr", {}, el("th", {}, "condition"), el("th", {}, "real outcomes"), el("th", {}, "the model's outcomes"))),
          el(
            "tbody",
            {},
            list.map((c) =>
              el(
                "tr",
                {},
                el("td", {}, el("code", {}, JSON.stringify(c.condition))),
                el("td", {}, el("ul", {}, c.real.map((r) => el("li", {}, el("code", {}, show(r)))))),
                el("td", {}, el("ul", {}, c.model.map((m) => el("li", {}, el("code", {}, show(m.outcome)), ` ${percent(m.probability)}`)))),
              ),
            ),
          ),
        )
      : el("p", { class: "muted" }, "None.");
}

// A kind's tree is scored by coverage; the joint tree (`all`, learned from episodes without
// states) by the geometric mean predictive probability of the steps.
function scoreName(kind) {
  return kind === "all" ? "mean predictive" : "coverage";
}
