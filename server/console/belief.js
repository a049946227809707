// Pictures of a belief from `GET /v1/sessions/{id}/belief?top=N`, chosen by the shape of the
// states' JSON, never by the domain's name: bars over the most likely states for any domain,
// and a heat map when the states carry a grid (a field that is a rectangular array of arrays
// of numbers) or cell positions (fields that are `[x, y]` pairs). Over a grid heat map the
// step's observation is drawn when it has the shape of an egocentric view (see `viewOf`): the
// agent as a triangle facing its direction, and the cells it saw outlined, like the paper's
// belief figure.

import { el, svg, percent, show } from "./dom.js";

const CELL = 26;

/** Keys whose values differ among the states (what tells them apart). */
function differing(states) {
  const keys = new Set(states.flatMap((s) => (s && typeof s === "object" && !Array.isArray(s) ? Object.keys(s) : [])));
  return [...keys].filter((k) => new Set(states.map((s) => JSON.stringify(s?.[k]))).size > 1);
}

function label(state, keys, variants) {
  if (!state || typeof state !== "object" || Array.isArray(state) || keys.length === 0) {
    const text = show(state);
    return text.length > 120 ? text.slice(0, 117) + "…" : text;
  }
  return keys
    .map((k) => {
      const v = JSON.stringify(state[k]);
      // A long value (a grid) is named by its variant among the states, not printed.
      if (v.length > 40) return `${k} #${variants.get(k).indexOf(v) + 1}`;
      return `${k}=${v}`;
    })
    .join(", ");
}

/** Bars over the top states. */
export function bars(top) {
  const keys = differing(top.map((t) => t.state));
  const variants = new Map(keys.map((k) => [k, [...new Set(top.map((t) => JSON.stringify(t.state?.[k])))]]));
  return el(
    "ol",
    { class: "bars", "aria-label": "most likely states" },
    top.map((t) =>
      el(
        "li",
        { title: JSON.stringify(t.state) },
        el("span", { class: "bar-label" }, label(t.state, keys, variants)),
        el("span", { class: "bar" }, el("span", { class: "bar-fill", style: `width: ${(t.probability * 100).toFixed(2)}%` })),
        el("span", { class: "bar-value" }, percent(t.probability)),
      ),
    ),
  );
}

function isGrid(v) {
  return (
    Array.isArray(v) &&
    v.length > 1 &&
    v.every((col) => Array.isArray(col) && col.length === v[0].length && col.length > 1 && col.every((x) => typeof x === "number"))
  );
}

function isPair(v) {
  return Array.isArray(v) && v.length === 2 && v.every((x) => Number.isInteger(x));
}

// A fixed palette by content number (the numbers are the domain's; no names are assumed).
const PALETTE = ["#ffffff", "#efe9dc", "#4a505a", "#8e6cc0", "#2f7fc1", "#c18b2f", "#d1b000", "#3aa35f", "#7a4f2a", "#2bb5a8", "#2e9e44", "#e4572e", "#ffb000"];

function codeColour(code) {
  if (Number.isInteger(code) && code >= 0 && code < PALETTE.length) return PALETTE[code];
  return `hsl(${(code * 67) % 360}, 55%, 60%)`;
}

/** The grid's shape, or null when the states have neither a grid nor cell positions. */
function layout(states) {
  const objects = states.filter((s) => s && typeof s === "object" && !Array.isArray(s));
  if (objects.length === 0) return null;
  const first = objects[0];
  const gridKey = Object.keys(first).find((k) => objects.every((s) => isGrid(s[k]) && s[k].length === first[k].length));
  const pairKeys = [...new Set(objects.flatMap((s) => Object.keys(s).filter((k) => isPair(s[k]))))];
  if (!gridKey && pairKeys.length === 0) return null;
  let width;
  let height;
  if (gridKey) {
    width = first[gridKey].length;
    height = first[gridKey][0].length;
  } else {
    const xs = objects.flatMap((s) => pairKeys.filter((k) => isPair(s[k])).map((k) => s[k][0]));
    const ys = objects.flatMap((s) => pairKeys.filter((k) => isPair(s[k])).map((k) => s[k][1]));
    width = Number.isInteger(first.width) ? first.width : Math.max(...xs) + 1;
    height = Number.isInteger(first.height) ? first.height : Math.max(...ys) + 1;
  }
  // A grid is drawn as its arrays run (y down); bare positions with y growing north.
  return { gridKey, pairKeys, width, height, yUp: !gridKey };
}

// Unit steps of a direction number 0..3: +x, +y, -x, -y (y grows down the grid's rows). A
// convention, so `viewOf` checks it against the belief before anything is drawn with it.
const DIRECTIONS = [
  [1, 0],
  [0, 1],
  [-1, 0],
  [0, -1],
];

/**
 * The cells an observation saw, when it has the shape of an egocentric view of the state's grid:
 * a square, odd-sized grid field (`view[i][j]`, i from left to right, j from the farthest row
 * to the agent's own, the agent at the bottom centre looking "up"), a position pair and a
 * direction number 0..3 that the state has under the same names. The view is accepted only if
 * every cell it shows inside the grid, but the agent's own, reads what the most likely state
 * holds there (the filter has just conditioned on it), so a look-alike field of another meaning
 * is never drawn as a view. Returns `{position, direction, cells: [[x, y], …]}` or null.
 */
function viewOf(observation, state, gridKey, width, height) {
  if (!observation || typeof observation !== "object" || Array.isArray(observation) || !gridKey || !state) return null;
  const viewKey = Object.keys(observation).find((k) => isGrid(observation[k]) && observation[k].length === observation[k][0].length && observation[k].length % 2 === 1);
  const positionKey = Object.keys(observation).find((k) => isPair(observation[k]) && isPair(state[k]));
  const directionKey = Object.keys(observation).find((k) => Number.isInteger(observation[k]) && observation[k] >= 0 && observation[k] < 4 && Number.isInteger(state[k]));
  if (!viewKey || !positionKey || !directionKey) return null;
  const view = observation[viewKey];
  const n = view.length;
  const half = (n - 1) / 2;
  const [px, py] = observation[positionKey];
  const d = observation[directionKey];
  const [fx, fy] = DIRECTIONS[d];
  const [rx, ry] = DIRECTIONS[(d + 1) % 4];
  const cells = [];
  let compared = 0;
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      const x = px + fx * (n - 1 - j) + rx * (i - half);
      const y = py + fy * (n - 1 - j) + ry * (i - half);
      if (x < 0 || x >= width || y < 0 || y >= height) continue;
      cells.push([x, y]);
      if (i === half && j === n - 1) continue;
      if (state[gridKey][x][y] !== view[i][j]) return null;
      compared++;
    }
  }
  if (compared === 0) return null;
  return { positionKey, position: [px, py], direction: [fx, fy], cells };
}

/**
 * A heat map of the belief, or null when the states have no grid shape. `observation` (the
 * step's, optional) is drawn over it when it is an egocentric view of the grid.
 */
export function heatmap(top, observation) {
  const shape = layout(top.map((t) => t.state));
  if (!shape || shape.width > 64 || shape.height > 64) return null;
  const { gridKey, width, height, yUp } = shape;
  const seen = viewOf(observation, top[0]?.state, gridKey, width, height);
  // The agent's position is drawn as the view's triangle, not as a mark.
  const pairKeys = shape.pairKeys.filter((k) => !seen || k !== seen.positionKey);
  const total = top.reduce((sum, t) => sum + t.probability, 0) || 1;
  const cells = Array.from({ length: width * height }, () => new Map());
  const marks = new Map(pairKeys.map((k) => [k, Array(width * height).fill(0)]));
  const index = (x, y) => x * height + y;
  for (const { state, probability } of top) {
    const p = probability / total;
    if (gridKey && isGrid(state[gridKey])) {
      state[gridKey].forEach((col, x) => col.forEach((code, y) => cells[index(x, y)].set(code, (cells[index(x, y)].get(code) || 0) + p)));
    }
    for (const k of pairKeys) {
      const v = state[k];
      if (isPair(v) && v[0] >= 0 && v[0] < width && v[1] >= 0 && v[1] < height) marks.get(k)[index(v[0], v[1])] += p;
    }
  }
  const picture = svg("svg", {
    class: "heatmap",
    width: width * CELL,
    height: height * CELL,
    viewBox: `0 0 ${width * CELL} ${height * CELL}`,
    role: "img",
    "aria-label": `belief heat map, ${width} by ${height} cells`,
    dataset: { width, height },
  });
  const codes = new Set();
  for (let x = 0; x < width; x++) {
    for (let y = 0; y < height; y++) {
      const px = x * CELL;
      const py = (yUp ? height - 1 - y : y) * CELL;
      const dist = [...cells[index(x, y)].entries()].sort((a, b) => b[1] - a[1]);
      dist.forEach(([c]) => codes.add(c));
      const g = svg("g", { class: "cell", dataset: { x, y } });
      // The cell is split in vertical stripes, one per content, as wide as its probability.
      let offset = 0;
      if (dist.length === 0) g.append(svg("rect", { x: px, y: py, width: CELL, height: CELL, fill: "#f4f4f4" }));
      for (const [code, p] of dist) {
        g.append(svg("rect", { x: px + offset, y: py, width: p * CELL, height: CELL, fill: codeColour(code) }));
        offset += p * CELL;
      }
      const uncertain = dist.length > 1;
      g.append(svg("rect", { class: uncertain ? "cell-border uncertain" : "cell-border", x: px + 0.5, y: py + 0.5, width: CELL - 1, height: CELL - 1 }));
      const parts = dist.map(([code, p]) => `content ${code}: ${percent(p)}`);
      for (const k of pairKeys) {
        const p = marks.get(k)[index(x, y)];
        if (p > 0) {
          parts.push(`${k}: ${percent(p)}`);
          g.append(svg("circle", { class: "mark", dataset: { key: k }, cx: px + CELL / 2, cy: py + CELL / 2, r: CELL / 3, "fill-opacity": Math.max(0.15, p).toFixed(3) }));
          g.append(svg("text", { x: px + CELL / 2, y: py + CELL / 2 + 4, "text-anchor": "middle", class: "mark-label" }, k.slice(0, 1)));
        }
      }
      g.append(svg("title", {}, `(${x}, ${y}) ${parts.join(", ")}`));
      picture.append(g);
    }
  }
  if (seen) {
    // Drawn after every cell so no cell covers an outline.
    const view = svg("g", { class: "view", "aria-label": `seen at this step: ${seen.cells.length} cells` });
    for (const [x, y] of seen.cells) {
      view.append(svg("rect", { class: "seen", x: x * CELL + 2, y: y * CELL + 2, width: CELL - 4, height: CELL - 4, dataset: { x, y } }));
    }
    const [ax, ay] = seen.position;
    const [fx, fy] = seen.direction;
    const cx = ax * CELL + CELL / 2;
    const cy = ay * CELL + CELL / 2;
    const r = CELL * 0.36;
    // A triangle pointing along the direction: its tip ahead, its base behind.
    const points = [
      [cx + fx * r, cy + fy * r],
      [cx - fx * r * 0.7 - fy * r * 0.8, cy - fy * r * 0.7 + fx * r * 0.8],
      [cx - fx * r * 0.7 + fy * r * 0.8, cy - fy * r * 0.7 - fx * r * 0.8],
    ];
    view.append(svg("polygon", { class: "agent", points: points.map((p) => p.map((v) => v.toFixed(1)).join(",")).join(" "), dataset: { x: ax, y: ay, dx: fx, dy: fy } }));
    picture.append(view);
  }
  const legend = el(
    "p",
    { class: "legend" },
    [...codes].sort((a, b) => a - b).map((c) => el("span", { class: "swatch-item" }, el("span", { class: "swatch", style: `background: ${codeColour(c)}` }), `${gridKey} ${c}`)),
    pairKeys.map((k) => el("span", { class: "swatch-item" }, el("span", { class: "swatch mark-swatch" }), `${k} (opacity: probability)`)),
    seen ? [el("span", { class: "swatch-item" }, el("span", { class: "swatch seen-swatch" }), "seen at this step"), el("span", { class: "swatch-item" }, "▲ the agent, facing its direction")] : null,
  );
  return el("figure", { class: "heatmap-figure" }, picture, legend, el("figcaption", {}, "Striped cells: the belief is unsure of their content; each stripe is as wide as its probability."));
}
