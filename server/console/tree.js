// A kind's candidate tree as an SVG picture: a node per candidate, placed by a tidy layout
// (leaves side by side, a parent centred over its children), coloured by coverage, the best
// node ringed, failed candidates crossed and labelled with their outcome. Nodes are buttons:
// focusable, and Enter or Space selects one as a click does.

import { svg, coverageColour, percent } from "./dom.js";

const DX = 46;
const DY = 64;
const R = 15;

/** Draws `nodes` (one kind's) and calls `onSelect(node)` when one is chosen. */
export function drawTree(nodes, best, onSelect) {
  const bySequence = new Map(nodes.map((n) => [n.sequence, n]));
  const children = new Map(nodes.map((n) => [n.sequence, []]));
  const roots = [];
  for (const n of nodes) {
    if (n.parent !== null && n.parent !== undefined && children.has(n.parent)) children.get(n.parent).push(n.sequence);
    else roots.push(n.sequence);
  }
  const position = new Map();
  let nextLeaf = 0;
  let depthMax = 0;
  // Iterative post-order, so a deep chain of refinements cannot overflow the stack.
  const stack = roots
    .slice()
    .reverse()
    .map((s) => [s, 0, false]);
  while (stack.length) {
    const [s, depth, visited] = stack.pop();
    const kids = children.get(s);
    if (!visited && kids.length) {
      stack.push([s, depth, true]);
      for (const k of kids.slice().reverse()) stack.push([k, depth + 1, false]);
      continue;
    }
    depthMax = Math.max(depthMax, depth);
    const x = kids.length ? (position.get(kids[0]).x + position.get(kids[kids.length - 1]).x) / 2 : nextLeaf++;
    position.set(s, { x, depth });
  }
  const width = Math.max(1, nextLeaf) * DX + DX;
  const height = (depthMax + 1) * DY + DY / 2;
  const at = (s) => ({ cx: DX / 2 + position.get(s).x * DX + DX / 2, cy: DY / 2 + position.get(s).depth * DY });
  const picture = svg("svg", { class: "tree", width, height, viewBox: `0 0 ${width} ${height}`, role: "group", "aria-label": `${nodes.length} candidates` });
  for (const n of nodes) {
    if (!position.has(n.sequence) || n.parent === null || n.parent === undefined || !bySequence.has(n.parent)) continue;
    const from = at(n.parent);
    const to = at(n.sequence);
    picture.append(svg("line", { class: "edge", x1: from.cx, y1: from.cy, x2: to.cx, y2: to.cy }));
  }
  for (const n of nodes) {
    if (!position.has(n.sequence)) continue;
    const { cx, cy } = at(n.sequence);
    const failed = n.outcome !== "ok";
    const isBest = n.sequence === best;
    const mean = n.alpha / (n.alpha + n.beta);
    const g = svg("g", {
      class: `node${failed ? " failed" : ""}${isBest ? " best" : ""}`,
      tabindex: 0,
      role: "button",
      dataset: { sequence: n.sequence, outcome: n.outcome },
      "aria-label": `node ${n.sequence}: ${n.outcome}, coverage ${percent(n.coverage)}${isBest ? ", best" : ""}`,
    });
    if (isBest) g.append(svg("circle", { class: "best-ring", cx, cy, r: R + 5 }));
    g.append(svg("circle", { class: "node-disc", cx, cy, r: R, fill: failed ? "#ddd" : coverageColour(n.coverage) }));
    if (failed) {
      g.append(svg("line", { class: "cross", x1: cx - 8, y1: cy - 8, x2: cx + 8, y2: cy + 8 }));
      g.append(svg("line", { class: "cross", x1: cx - 8, y1: cy + 8, x2: cx + 8, y2: cy - 8 }));
    }
    g.append(svg("text", { x: cx, y: cy + 4, "text-anchor": "middle", class: "node-label" }, String(n.sequence)));
    g.append(svg("text", { x: cx, y: cy + R + 12, "text-anchor": "middle", class: "node-caption" }, failed ? n.outcome : percent(n.coverage)));
    g.append(svg("title", {}, `node ${n.sequence}${n.parent != null ? ` (refines ${n.parent})` : ""}: ${n.outcome}; coverage ${percent(n.coverage)}, train ${percent(n.train_coverage)}, test ${percent(n.test_coverage)}; Beta mean ${mean.toFixed(3)}${isBest ? "; best" : ""}`));
    g.addEventListener("click", () => onSelect(n));
    g.addEventListener("keydown", (event) => {
      if (event.key === "Enter" || event.key === " ") {
        event.preventDefault();
        onSelect(n);
      }
    });
    picture.append(g);
  }
  return picture;
}
