// Sessions: the list, a form that creates one (domain, models, world seed), and a session's
// page: Plan and Step (or an action chosen by hand), the reward, the history as a timeline
// that can be scrubbed, and the belief as bars and, when the domain's picture description (or
// the states' shape) gives a board, a heat map.
// Scrubbing the timeline to a past step shows the belief that step left
// (`GET /v1/sessions/{id}/steps/{step}/belief`), with that step's observation drawn over it.

import * as api from "./api.js";
import { el, field, replace, show, showError } from "./dom.js";
import { bars, heatmap } from "./belief.js";

const TOP = 50;

export async function render(main, [id], signal) {
  if (id) return session(main, id, signal);
  const [list, domains, sets] = await Promise.all([
    api.get("/v1/sessions", { signal }),
    api.get("/v1/domains", { signal }),
    api.get("/v1/model-sets", { signal }),
  ]);
  const domain = el("select", { name: "domain", id: "session-domain" }, domains.domains.map((d) => el("option", { value: d.name }, d.name)));
  const models = el("select", { name: "models", id: "session-models" });
  const fillModels = () => {
    replace(
      models,
      el("option", { value: "oracle" }, "oracle (the domain's ground truth)"),
      sets.model_sets.filter((s) => s.domain === domain.value).map((s) => el("option", { value: s.id }, `model set ${s.id.slice(0, 8)}${s.run_id ? ` (run ${s.run_id.slice(0, 8)})` : ""}`)),
    );
  };
  domain.addEventListener("change", fillModels);
  fillModels();
  const worldSeed = el("input", { type: "number", name: "world", id: "session-world-seed", min: 0, value: 1 });
  const seed = el("input", { type: "number", name: "seed", id: "session-seed", min: 0, placeholder: "random" });
  const planner = el(
    "select",
    { name: "planner", id: "session-planner" },
    el("option", { value: "" }, "the domain's planner"),
    el("option", { value: "lookahead" }, "lookahead (the default planner)"),
    el("option", { value: "belief_search" }, "belief search (the paper's)"),
    el("option", { value: "pomcp" }, "POMCP"),
  );
  const status = el("p", { class: "error", role: "alert" });
  const form = el(
    "form",
    { id: "new-session", class: "card" },
    el("h2", {}, "New session"),
    field("Domain", domain, "domain"),
    field("Models", models, "models"),
    field("World seed", worldSeed, "world"),
    field("Planner seed", seed, "seed"),
    field("Planner", planner, "planner"),
    el("button", { type: "submit", id: "create-session" }, "Create"),
    status,
  );
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const body = { domain: domain.value, models: models.value, world: { seed: Number(worldSeed.value || 0) } };
    if (seed.value !== "") body.seed = Number(seed.value);
    if (planner.value) body.planner = { kind: planner.value };
    try {
      const created = await api.post("/v1/sessions", body);
      location.hash = `#/sessions/${encodeURIComponent(created.id)}`;
    } catch (error) {
      showError(form, error, status);
    }
  });
  const rows = list.sessions.map((s) =>
    el(
      "tr",
      {},
      el("td", {}, el("a", { href: `#/sessions/${encodeURIComponent(s.id)}` }, s.id.slice(0, 8))),
      el("td", {}, s.domain),
      el("td", {}, s.models === "oracle" ? "oracle" : s.models.slice(0, 8)),
      el("td", {}, String(s.steps)),
      el("td", {}, s.ended ? "ended" : "open"),
      el("td", {}, s.created_at),
    ),
  );
  replace(
    main,
    el("h1", {}, "Sessions"),
    form,
    el(
      "table",
      { id: "sessions" },
      el("thead", {}, el("tr", {}, ["session", "domain", "models", "steps", "state", "created"].map((h) => el("th", {}, h)))),
      el("tbody", {}, rows.length ? rows : el("tr", {}, el("td", { colspan: 6, class: "muted" }, "No sessions yet."))),
    ),
  );
}

async function session(main, id, signal) {
  const path = `/v1/sessions/${encodeURIComponent(id)}`;
  let view = await api.get(path, { signal });
  const domain = await api.get(`/v1/domains/${encodeURIComponent(view.domain)}`, { signal });
  const summary = el("p", { id: "session-summary" });
  const reward = el("p", { id: "reward", class: "reward" });
  const planned = el("p", { id: "planned", class: "muted" }, "Press Plan to ask the planner for an action.");
  const status = el("p", { class: "error", role: "alert", id: "session-error" });
  const action = el(
    "select",
    { id: "action", "aria-label": "action" },
    domain.actions.map((a, i) => el("option", { value: String(i) }, show(a))),
  );
  const planButton = el("button", { type: "button", id: "plan" }, "Plan");
  const stepButton = el("button", { type: "button", id: "step" }, "Step");
  const beliefBox = el("section", { id: "belief", "aria-label": "belief" });
  const timeline = el("section", { id: "history", "aria-label": "history" });
  let busy = false;

  const refresh = async () => {
    view = await api.get(path, { signal });
    const belief = await api.get(`${path}/belief?top=${TOP}`, { signal });
    const history = view.history || [];
    const total = history.reduce((sum, s) => sum + (s.reward || 0), 0);
    replace(summary, `${view.domain} · models ${view.models} · ${view.steps} steps · `, el("strong", { id: "session-state" }, view.ended ? (view.done ? "episode done" : "ended (step limit)") : "open"));
    replace(reward, `Total reward: `, el("strong", { id: "total-reward" }, total.toFixed(2)), history.length ? ` (last step: ${(history[history.length - 1].reward ?? 0).toFixed(2)})` : "");
    planButton.disabled = view.ended;
    stepButton.disabled = view.ended;
    action.disabled = view.ended;
    if (view.planning?.warning) status.textContent = view.planning.warning;
    // The belief shown follows the step chosen on the timeline; the last is the current one.
    let shown = 0;
    const showStep = async (i) => {
      const mine = ++shown;
      const last = i === history.length - 1 || history.length === 0;
      const observation = history[i]?.observation;
      if (last) return drawBelief(beliefBox, belief, observation, null, domain.picture);
      replace(beliefBox, el("h2", {}, "Belief"), el("p", { class: "muted" }, `Loading the belief after step ${history[i].step}…`));
      try {
        const past = await api.get(`${path}/steps/${history[i].step}/belief?top=${TOP}`, { signal });
        if (mine === shown) drawBelief(beliefBox, past, observation, history[i].step, domain.picture);
      } catch (error) {
        if (error.name === "AbortError" || mine !== shown) return;
        replace(beliefBox, el("h2", {}, "Belief"), el("p", { class: "error", role: "alert", id: "belief-error" }, error.message));
      }
    };
    drawHistory(timeline, history, showStep);
  };

  const guard = (work) => async () => {
    if (busy) return;
    busy = true;
    planButton.disabled = stepButton.disabled = true;
    status.textContent = "";
    try {
      await work();
    } catch (error) {
      if (error.name !== "AbortError") status.textContent = error.message;
    } finally {
      busy = false;
      if (!signal.aborted) await refresh().catch((error) => (status.textContent = error.message));
    }
  };
  planButton.addEventListener(
    "click",
    guard(async () => {
      const plan = await api.post(`${path}/plan`, undefined, { signal });
      action.value = String(plan.index);
      replace(planned, "The planner (", plan.planner, ") chooses ", el("strong", { id: "planned-action" }, show(plan.action)), plan.value != null ? `, value ${plan.value.toFixed(3)}` : "", plan.fallback ? ` (fallback: ${plan.fallback})` : "", ". Press Step to take it.");
    }),
  );
  stepButton.addEventListener(
    "click",
    guard(async () => {
      const chosen = domain.actions[Number(action.value)];
      const answer = await api.post(`${path}/step`, { action: chosen }, { signal });
      replace(planned, "Took ", el("strong", {}, show(chosen)), "; observed ", el("code", {}, show(answer.observation)), answer.reward != null ? `, reward ${answer.reward.toFixed(2)}` : "", answer.ended ? ". The session has ended." : ".");
    }),
  );

  replace(
    main,
    el("p", {}, el("a", { href: "#/sessions" }, "← Sessions")),
    el("h1", {}, `Session ${id.slice(0, 8)}`),
    summary,
    el("div", { class: "controls card" }, planButton, field("Action", action, "action"), stepButton, planned, reward, status),
    el("div", { class: "columns" }, beliefBox, timeline),
  );
  await refresh();
}

/**
 * The belief (after step `step`, or the current one when `step` is null), drawn as the domain's
 * picture description says (`picture`, null: by the states' shape).
 */
function drawBelief(box, belief, observation, step, picture) {
  const map = heatmap(belief.top, observation, picture);
  replace(
    box,
    el("h2", {}, "Belief"),
    el("p", { id: "belief-when", dataset: { step: step ?? "current" } }, step === null ? "The current belief." : `The belief after step ${step} (scrub to the last step for the current one).`),
    el("p", { class: "muted", id: "belief-stats" }, `${belief.particles} particles, ${belief.distinct} distinct states, entropy ${belief.entropy.toFixed(3)}, effective sample size ${belief.effective_sample_size.toFixed(1)}`),
    map,
    el("h3", {}, `The ${belief.top.length} most likely states`),
    bars(belief.top.slice(0, 12), picture),
    el("details", {}, el("summary", {}, "Text picture"), el("pre", { class: "picture" }, belief.picture)),
  );
}

function drawHistory(box, history, onSelect) {
  const detail = el("div", { id: "history-detail", class: "step-detail" });
  const select = (i) => {
    onSelect(i);
    const s = history[i];
    if (!s) return replace(detail, el("p", { class: "muted" }, "No steps yet."));
    for (const item of box.querySelectorAll(".timeline li")) item.classList.toggle("selected", Number(item.dataset.step) === i);
    scrub.value = String(i);
    replace(
      detail,
      el("h3", {}, `Step ${s.step}`),
      el("dl", {}, el("dt", {}, "action"), el("dd", {}, show(s.action)), el("dt", {}, "observation"), el("dd", {}, el("code", { class: "wrap" }, JSON.stringify(s.observation))), el("dt", {}, "reward"), el("dd", {}, s.reward == null ? "–" : s.reward.toFixed(2)), el("dt", {}, "done"), el("dd", {}, String(s.done)), s.filter ? [el("dt", {}, "filter"), el("dd", {}, show(s.filter))] : null),
    );
  };
  const scrub = el("input", { type: "range", min: 0, max: Math.max(0, history.length - 1), value: Math.max(0, history.length - 1), id: "scrub", "aria-label": "scrub the history", disabled: history.length === 0 });
  scrub.addEventListener("input", () => select(Number(scrub.value)));
  const items = history.map((s, i) =>
    el(
      "li",
      { dataset: { step: i }, class: s.reward ? (s.reward > 0 ? "positive" : "negative") : "" },
      el("button", { type: "button", onclick: () => select(i) }, `${s.step}: ${show(s.action)}`, s.reward ? ` (${s.reward > 0 ? "+" : ""}${s.reward})` : "", s.done ? " ■" : ""),
    ),
  );
  replace(box, el("h2", {}, "History"), scrub, el("ol", { class: "timeline" }, items), detail);
  select(history.length - 1);
}
