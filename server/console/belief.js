// Pictures of a belief from `GET /v1/sessions/{id}/belief?top=N`: bars over the most likely
// states for any domain, and a heat map of the board when there is one, like the paper's belief
// figure. What the board is comes from the domain's picture description (`picture` in
// `GET /v1/domains/{name}`, the `[picture]` table of its `domain.toml`): its grid field and the
// names and colours of the cell codes, its fixed places, areas and marks, the observation's
// egocentric view. A domain without one is drawn by the shape of its states' JSON alone: a
// grid (a field that is a rectangular array of arrays of numbers) or cell positions (fields
// that are `[x, y]` pairs), and a view recognised by its shape (see `viewByShape`). Nothing
// here knows a domain or a field by its name, and every name the description gives is shown as
// text.

import { el, svg, percent, show } from "./dom.js";

const CELL = 26;

function isObject(v) {
  return v !== null && typeof v === "object" && !Array.isArray(v);
}

/** Keys whose values differ among the states (what tells them apart). */
function differing(states) {
  const keys = new Set(states.flatMap((s) => (isObject(s) ? Object.keys(s) : [])));
  return [...keys].filter((k) => new Set(states.map((s) => JSON.stringify(s?.[k]))).size > 1);
}

/** A value read as a code: a number, or false/true as 0/1 (else null). */
function codeOf(v) {
  if (Number.isInteger(v) && v >= 0) return v;
  if (typeof v === "boolean") return v ? 1 : 0;
  return null;
}

/** The description's name of a categorical field's value, or null. */
function categoryName(picture, key, value) {
  const category = (picture?.categories || []).find((c) => c.field === key);
  const code = codeOf(value);
  if (!category || code === null) return null;
  const name = category.names?.length ? category.names[code] : (picture.codes || []).find((c) => c.code === code)?.name;
  return name === undefined ? null : `${category.what} ${name}`;
}

function label(state, keys, variants, picture) {
  if (!isObject(state) || keys.length === 0) {
    const text = show(state);
    return text.length > 120 ? text.slice(0, 117) + "…" : text;
  }
  return keys
    .map((k) => {
      const named = categoryName(picture, k, state[k]);
      if (named) return named;
      const v = JSON.stringify(state[k]);
      // A long value (a grid) is named by its variant among the states, not printed.
      if (v.length > 40) return `${k} #${variants.get(k).indexOf(v) + 1}`;
      return `${k}=${v}`;
    })
    .join(", ");
}

/** Bars over the top states, labelled by what tells them apart (by the names `picture` gives). */
export function bars(top, picture) {
  const keys = differing(top.map((t) => t.state));
  const variants = new Map(keys.map((k) => [k, [...new Set(top.map((t) => JSON.stringify(t.state?.[k])))]]));
  return el(
    "ol",
    { class: "bars", "aria-label": "most likely states" },
    top.map((t) =>
      el(
        "li",
        { title: JSON.stringify(t.state) },
        el("span", { class: "bar-label" }, label(t.state, keys, variants, picture)),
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

function isColumns(v) {
  return Array.isArray(v) && v.length > 0 && v.every((col) => Array.isArray(col));
}

function isPair(v) {
  return Array.isArray(v) && v.length === 2 && v.every((x) => Number.isInteger(x));
}

// Colours by content number where nothing names the codes (the numbers are the domain's).
const PALETTE = ["#ffffff", "#efe9dc", "#4a505a", "#8e6cc0", "#2f7fc1", "#c18b2f", "#d1b000", "#3aa35f", "#7a4f2a", "#2bb5a8", "#2e9e44", "#e4572e", "#ffb000"];
const AREA = "#c9b48a";

function codeColour(code) {
  if (Number.isInteger(code) && code >= 0 && code < PALETTE.length) return PALETTE[code];
  return `hsl(${(code * 67) % 360}, 55%, 60%)`;
}

/** A description's colour, used only when it is `#rgb` or `#rrggbb` (the server checks it too). */
function colourOf(colour, fallback) {
  return typeof colour === "string" && /^#(?:[0-9a-fA-F]{3}){1,2}$/.test(colour) ? colour : fallback;
}

/** A board's extent: a number, or the state's field holding it. */
function extent(state, e) {
  const n = typeof e === "string" ? state[e] : e;
  return Number.isInteger(n) && n > 0 ? n : null;
}

/**
 * The board as the domain's picture description draws it, or null. A board says its size, its
 * contents cell by cell (`contents(state)`: `[x, y, key]`, each key named by `look`), its marks
 * (`{key, label, colour, at(state)}`), and how the observation's view is found (`view`).
 */
function describedBoard(states, picture) {
  const grid = picture.grid;
  const codes = picture.codes || [];
  const places = picture.places || [];
  const areas = picture.areas || [];
  const marks = picture.marks || [];
  if (!grid && places.length + areas.length + marks.length === 0) return null;
  const first = states[0];
  let width;
  let height;
  if (grid) {
    if (!isColumns(first[grid])) return null;
    width = first[grid].length;
    height = Math.max(...first[grid].map((c) => c.length));
  } else {
    width = extent(first, picture.width);
    height = extent(first, picture.height);
  }
  if (!width || !height) return null;
  const contents = (state) => {
    const out = [];
    if (grid && isColumns(state[grid])) state[grid].forEach((col, x) => col.forEach((code, y) => codeOf(code) !== null && out.push([x, y, `code:${codeOf(code)}`])));
    for (const place of places) {
      (place.at || []).forEach(([x, y], i) => {
        const code = place.field ? codeOf(state[place.field]?.[i]) : place.code;
        if (code !== null && code !== undefined) out.push([x, y, `code:${code}`]);
      });
    }
    areas.forEach((area, a) => {
      for (const item of Array.isArray(state[area.field]) ? state[area.field] : []) {
        const name = area.label && typeof item?.[area.label] === "string" ? item[area.label] : area.name;
        for (const cell of Array.isArray(item?.[area.cells]) ? item[area.cells] : []) if (isPair(cell)) out.push([cell[0], cell[1], `area:${a}:${name}`]);
      }
    });
    return out;
  };
  const look = (key) => {
    const [kind, index, ...rest] = key.split(":");
    if (kind === "area") {
      const area = areas[Number(index)];
      return { name: rest.join(":"), legend: area.name, colour: colourOf(area.colour, AREA), order: 1e9 + Number(index) };
    }
    const code = Number(index);
    const entry = codes.find((c) => c.code === code);
    return { name: entry ? entry.name : `code ${code}`, colour: colourOf(entry?.colour, codeColour(code)), order: code };
  };
  const at = (mark) => (state) => {
    if (mark.field) return isPair(state[mark.field]) ? state[mark.field] : null;
    const x = state[mark.x];
    const y = mark.y ? state[mark.y] : 0;
    return Number.isInteger(x) && Number.isInteger(y) ? [x, y] : null;
  };
  const yUp = picture.y_axis === "up";
  return {
    width,
    height,
    yUp,
    contents,
    look,
    marks: marks.map((m) => ({ key: m.name, name: m.name, label: m.char, colour: colourOf(m.colour, null), at: at(m) })),
    view: (observation) => describedView(observation, picture, width, height, yUp),
  };
}

/** The board by the states' shape alone (no description), or null. */
function shapeBoard(states) {
  const first = states[0];
  const gridKey = Object.keys(first).find((k) => states.every((s) => isGrid(s[k]) && s[k].length === first[k].length));
  const pairKeys = [...new Set(states.flatMap((s) => Object.keys(s).filter((k) => isPair(s[k]))))];
  if (!gridKey && pairKeys.length === 0) return null;
  let width;
  let height;
  if (gridKey) {
    width = first[gridKey].length;
    height = first[gridKey][0].length;
  } else {
    const cells = states.flatMap((s) => pairKeys.filter((k) => isPair(s[k])).map((k) => s[k]));
    width = Math.max(...cells.map((c) => c[0])) + 1;
    height = Math.max(...cells.map((c) => c[1])) + 1;
  }
  const contents = (state) => {
    const out = [];
    if (gridKey && isGrid(state[gridKey])) state[gridKey].forEach((col, x) => col.forEach((code, y) => out.push([x, y, `code:${code}`])));
    return out;
  };
  const look = (key) => {
    const code = Number(key.slice(5));
    return { name: `${gridKey} ${code}`, colour: codeColour(code), order: code };
  };
  // A grid is drawn as its arrays run (y down); bare positions with y growing north.
  return {
    width,
    height,
    yUp: !gridKey,
    contents,
    look,
    marks: pairKeys.map((k) => ({ key: k, name: k, label: k.slice(0, 1), colour: null, at: (s) => (isPair(s[k]) ? s[k] : null) })),
    view: (observation, state) => viewByShape(observation, state, gridKey, width, height),
  };
}

// Unit steps of a direction number 0..3 when no description gives them: +x, +y, -x, -y (y
// grows down the grid's rows). A guess, so `viewByShape` checks it against the belief before
// anything is drawn with it.
const DIRECTIONS = [
  [1, 0],
  [0, 1],
  [-1, 0],
  [0, -1],
];

/**
 * The world cells of an egocentric view (`view[i][j]`, i from left to right, j from the farthest
 * row to the agent's own, the agent at the bottom centre looking "up") seen from `position`
 * facing `[fx, fy]`, inside the board; `compare(x, y, i, j)` may refuse a cell (returns false).
 */
function viewCells(view, position, [fx, fy], yUp, width, height, compare) {
  const n = view.length;
  const rows = Math.max(...view.map((c) => c.length));
  const half = (n - 1) / 2;
  // The agent's right: a quarter turn clockwise as the board is drawn.
  const [rx, ry] = yUp ? [fy, -fx] : [-fy, fx];
  const [px, py] = position;
  const cells = [];
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < rows; j++) {
      const x = px + fx * (rows - 1 - j) + rx * (i - half);
      const y = py + fy * (rows - 1 - j) + ry * (i - half);
      if (!Number.isInteger(x) || !Number.isInteger(y) || x < 0 || x >= width || y < 0 || y >= height) continue;
      if (compare && !compare(x, y, i, j)) return null;
      cells.push([x, y]);
    }
  }
  return cells;
}

/**
 * The cells an observation saw, as the description says: its `view` field, seen from the mark
 * that has a `facing` (its position and direction read from the observation under the same
 * field names), the direction's step from `directions`. Returns `{positionKey, position,
 * direction, cells}` or null.
 */
function describedView(observation, picture, width, height, yUp) {
  if (!picture.view || !isObject(observation) || !isColumns(observation[picture.view])) return null;
  const mark = (picture.marks || []).find((m) => m.facing && m.field);
  if (!mark) return null;
  const position = observation[mark.field];
  const step = (picture.directions || [])[observation[mark.facing]];
  if (!isPair(position) || !isPair(step)) return null;
  const cells = viewCells(observation[picture.view], position, step, yUp, width, height, null);
  return cells && cells.length ? { positionKey: mark.name, position, direction: step, cells } : null;
}

/**
 * The cells an observation saw, when nothing describes it but it has the shape of an egocentric
 * view of the state's grid: a square, odd-sized grid field, a position pair and a direction
 * number 0..3 that the state has under the same names. The view is accepted only if every cell
 * it shows inside the grid, but the agent's own, reads what the most likely state holds there
 * (the filter has just conditioned on it), so a look-alike field of another meaning is never
 * drawn as a view. Returns `{positionKey, position, direction, cells: [[x, y], …]}` or null.
 */
function viewByShape(observation, state, gridKey, width, height) {
  if (!isObject(observation) || !gridKey || !state) return null;
  const viewKey = Object.keys(observation).find((k) => isGrid(observation[k]) && observation[k].length === observation[k][0].length && observation[k].length % 2 === 1);
  const positionKey = Object.keys(observation).find((k) => isPair(observation[k]) && isPair(state[k]));
  const directionKey = Object.keys(observation).find((k) => Number.isInteger(observation[k]) && observation[k] >= 0 && observation[k] < 4 && Number.isInteger(state[k]));
  if (!viewKey || !positionKey || !directionKey) return null;
  const view = observation[viewKey];
  const n = view.length;
  const direction = DIRECTIONS[observation[directionKey]];
  let compared = 0;
  const same = (x, y, i, j) => {
    if (i === (n - 1) / 2 && j === n - 1) return true;
    compared++;
    return state[gridKey][x][y] === view[i][j];
  };
  const cells = viewCells(view, observation[positionKey], direction, false, width, height, same);
  if (!cells || compared === 0) return null;
  return { positionKey, position: observation[positionKey], direction, cells };
}

/**
 * A heat map of the belief, or null when there is no board. `observation` (the step's,
 * optional) is drawn over it when it is an egocentric view; `picture` is the domain's picture
 * description (null: the states' shape decides).
 */
export function heatmap(top, observation, picture) {
  const states = top.map((t) => t.state).filter(isObject);
  if (states.length === 0) return null;
  const board = picture ? describedBoard(states, picture) : shapeBoard(states);
  if (!board || board.width > 64 || board.height > 64) return null;
  const { width, height, yUp, look } = board;
  const seen = board.view(observation, top[0]?.state);
  // The agent's position is drawn as the view's triangle, not as a mark.
  const marks = board.marks.filter((m) => !seen || m.key !== seen.positionKey);
  const total = top.reduce((sum, t) => sum + t.probability, 0) || 1;
  const cells = Array.from({ length: width * height }, () => new Map());
  const weights = new Map(marks.map((m) => [m.key, Array(width * height).fill(0)]));
  const inside = (x, y) => Number.isInteger(x) && Number.isInteger(y) && x >= 0 && x < width && y >= 0 && y < height;
  const index = (x, y) => x * height + y;
  for (const { state, probability } of top) {
    if (!isObject(state)) continue;
    const p = probability / total;
    // A cell's content counted once per state (the last one written, as the text picture draws).
    const here = new Map();
    for (const [x, y, key] of board.contents(state)) if (inside(x, y)) here.set(index(x, y), key);
    for (const [i, key] of here) cells[i].set(key, (cells[i].get(key) || 0) + p);
    for (const m of marks) {
      const v = m.at(state);
      if (v && inside(v[0], v[1])) weights.get(m.key)[index(v[0], v[1])] += p;
    }
  }
  const row = (y) => (yUp ? height - 1 - y : y);
  const picture_ = svg("svg", {
    class: "heatmap",
    width: width * CELL,
    height: height * CELL,
    viewBox: `0 0 ${width * CELL} ${height * CELL}`,
    role: "img",
    "aria-label": `belief heat map, ${width} by ${height} cells`,
    dataset: { width, height },
  });
  const shown = new Map();
  for (let x = 0; x < width; x++) {
    for (let y = 0; y < height; y++) {
      const px = x * CELL;
      const py = row(y) * CELL;
      const dist = [...cells[index(x, y)].entries()].sort((a, b) => b[1] - a[1]);
      const g = svg("g", { class: "cell", dataset: { x, y } });
      // The cell is split in vertical stripes, one per content, as wide as its probability.
      let offset = 0;
      if (dist.length === 0) g.append(svg("rect", { x: px, y: py, width: CELL, height: CELL, fill: "#f4f4f4" }));
      const parts = [];
      for (const [key, p] of dist) {
        const l = look(key);
        shown.set(l.legend ?? l.name, l);
        g.append(svg("rect", { class: "content", x: px + offset, y: py, width: p * CELL, height: CELL, fill: l.colour, dataset: { content: l.name } }));
        offset += p * CELL;
        parts.push(`${l.name}: ${percent(p)}`);
      }
      const uncertain = dist.length > 1;
      g.append(svg("rect", { class: uncertain ? "cell-border uncertain" : "cell-border", x: px + 0.5, y: py + 0.5, width: CELL - 1, height: CELL - 1 }));
      for (const m of marks) {
        const p = weights.get(m.key)[index(x, y)];
        if (p > 0) {
          parts.push(`${m.name}: ${percent(p)}`);
          g.append(svg("circle", { class: "mark", dataset: { key: m.key }, cx: px + CELL / 2, cy: py + CELL / 2, r: CELL / 3, "fill-opacity": Math.max(0.15, p).toFixed(3), style: m.colour ? `fill: ${m.colour}` : undefined }));
          g.append(svg("text", { x: px + CELL / 2, y: py + CELL / 2 + 4, "text-anchor": "middle", class: "mark-label" }, m.label));
        }
      }
      g.append(svg("title", {}, `(${x}, ${y}) ${parts.join(", ")}`));
      picture_.append(g);
    }
  }
  if (seen) {
    // Drawn after every cell so no cell covers an outline.
    const view = svg("g", { class: "view", "aria-label": `seen at this step: ${seen.cells.length} cells` });
    for (const [x, y] of seen.cells) {
      view.append(svg("rect", { class: "seen", x: x * CELL + 2, y: row(y) * CELL + 2, width: CELL - 4, height: CELL - 4, dataset: { x, y } }));
    }
    const [ax, ay] = seen.position;
    const [fx, fy] = seen.direction;
    // The direction as drawn: y flipped on a board whose y grows upward.
    const [sx, sy] = [fx, yUp ? -fy : fy];
    const cx = ax * CELL + CELL / 2;
    const cy = row(ay) * CELL + CELL / 2;
    const r = CELL * 0.36;
    // A triangle pointing along the direction: its tip ahead, its base behind.
    const points = [
      [cx + sx * r, cy + sy * r],
      [cx - sx * r * 0.7 - sy * r * 0.8, cy - sy * r * 0.7 + sx * r * 0.8],
      [cx - sx * r * 0.7 + sy * r * 0.8, cy - sy * r * 0.7 - sx * r * 0.8],
    ];
    view.append(svg("polygon", { class: "agent", points: points.map((p) => p.map((v) => v.toFixed(1)).join(",")).join(" "), dataset: { x: ax, y: ay, dx: fx, dy: fy } }));
    picture_.append(view);
  }
  const legend = el(
    "p",
    { class: "legend" },
    [...shown.entries()]
      .sort((a, b) => a[1].order - b[1].order)
      .map(([name, l]) => el("span", { class: "swatch-item", dataset: { content: name } }, el("span", { class: "swatch", style: `background: ${l.colour}` }), name)),
    marks.map((m) => el("span", { class: "swatch-item", dataset: { mark: m.key } }, el("span", { class: "swatch mark-swatch", style: m.colour ? `background: ${m.colour}` : undefined }), `${m.name} (opacity: probability)`)),
    seen ? [el("span", { class: "swatch-item" }, el("span", { class: "swatch seen-swatch" }), "seen at this step"), el("span", { class: "swatch-item" }, "▲ the agent, facing its direction")] : null,
  );
  return el("figure", { class: "heatmap-figure" }, picture_, legend, el("figcaption", {}, "Striped cells: the belief is unsure of their content; each stripe is as wide as its probability."));
}
