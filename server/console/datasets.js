// Datasets: the list, a form that makes one from a domain's demonstrations, and an episode
// step by step, each state drawn with the domain's text picture.

import * as api from "./api.js";
import { el, field, replace, show, showError } from "./dom.js";

export async function render(main, [id, episode], signal) {
  if (id) return episodePage(main, id, Number(episode || 0), signal);
  const [list, domains] = await Promise.all([api.get("/v1/datasets", { signal }), api.get("/v1/domains", { signal })]);
  const domain = el("select", { id: "dataset-domain", name: "domain" }, domains.domains.map((d) => el("option", { value: d.name }, d.name)));
  const status = el("p", { class: "error", role: "alert" });
  const form = el("form", { id: "new-dataset", class: "card" }, el("h2", {}, "New dataset from a domain's demonstrations"), field("Domain", domain, "domain"), el("button", { type: "submit" }, "Create"), status);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    try {
      const d = await api.post("/v1/datasets", { domain: domain.value, demos: true });
      location.hash = `#/datasets/${encodeURIComponent(d.id)}`;
    } catch (error) {
      showError(form, error, status);
    }
  });
  replace(
    main,
    el("h1", {}, "Datasets"),
    form,
    el(
      "table",
      { id: "datasets" },
      el("thead", {}, el("tr", {}, ["dataset", "domain", "episodes", "steps", "split", "created"].map((h) => el("th", {}, h)))),
      el(
        "tbody",
        {},
        list.datasets.length
          ? list.datasets.map((d) =>
              el(
                "tr",
                {},
                el("td", {}, el("a", { href: `#/datasets/${encodeURIComponent(d.id)}` }, d.name)),
                el("td", {}, d.domain + (d.observation_only ? " (observation-only)" : "")),
                el("td", {}, String(d.episodes)),
                el("td", {}, String(d.steps)),
                el("td", {}, `${d.split.train_episodes} train / ${d.split.test_episodes} test`),
                el("td", {}, d.created_at),
              ),
            )
          : el("tr", {}, el("td", { colspan: 6, class: "muted" }, "No datasets yet.")),
      ),
    ),
  );
}

async function episodePage(main, id, index, signal) {
  const base = `/v1/datasets/${encodeURIComponent(id)}`;
  const dataset = await api.get(base, { signal });
  const episode = await api.get(`${base}/episodes/${index}`, { signal });
  const steps = episode.steps;
  const view = el("div", { id: "episode-step" });
  const slider = el("input", { type: "range", id: "episode-scrub", min: 0, max: Math.max(0, steps.length - 1), value: 0, "aria-label": "step" });
  const show_ = (i) => {
    const s = steps[i];
    if (!s) return replace(view, el("p", { class: "muted" }, "An empty episode."));
    replace(
      view,
      el("h3", {}, `Step ${i} of ${steps.length}`),
      el("div", { class: "columns" }, el("div", {}, el("h4", {}, "state"), el("pre", { class: "picture" }, s.state_picture ?? "(not seen: an observation-only dataset)")), el("div", {}, el("h4", {}, "observation"), el("pre", { class: "picture" }, s.observation_picture))),
      el("dl", {}, el("dt", {}, "action"), el("dd", {}, show(s.step.action)), el("dt", {}, "reward"), el("dd", {}, String(s.step.reward)), el("dt", {}, "done"), el("dd", {}, String(s.step.done))),
      el("details", {}, el("summary", {}, "JSON"), el("pre", {}, JSON.stringify(s.step, null, 1))),
    );
  };
  slider.addEventListener("input", () => show_(Number(slider.value)));
  const pick = el("select", { id: "episode-pick", "aria-label": "episode" }, Array.from({ length: dataset.episodes }, (_, i) => el("option", { value: String(i), selected: i === index }, `episode ${i}`)));
  pick.addEventListener("change", () => (location.hash = `#/datasets/${encodeURIComponent(id)}/${pick.value}`));
  replace(main, el("p", {}, el("a", { href: "#/datasets" }, "← Datasets")), el("h1", {}, dataset.name), el("p", { class: "muted" }, `${dataset.domain}${dataset.observation_only ? " · observation-only" : ""} · ${dataset.episodes} episodes · ${dataset.steps} steps · ${dataset.split.rule}`), el("div", { class: "controls card" }, pick, slider), view);
  show_(0);
}
