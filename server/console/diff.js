// A line diff (longest common subsequence of lines), drawn as text: ` ` kept, `-` the parent's
// line, `+` the child's.

import { el } from "./dom.js";

/** The diff of two texts as `[kind, line]` pairs, kind one of " ", "-", "+". */
export function lineDiff(before, after) {
  const a = before.split("\n");
  const b = after.split("\n");
  const n = a.length;
  const m = b.length;
  // lengths[i][j]: the LCS length of a[i..] and b[j..].
  const lengths = Array.from({ length: n + 1 }, () => new Uint32Array(m + 1));
  for (let i = n - 1; i >= 0; i--) {
    for (let j = m - 1; j >= 0; j--) {
      lengths[i][j] = a[i] === b[j] ? lengths[i + 1][j + 1] + 1 : Math.max(lengths[i + 1][j], lengths[i][j + 1]);
    }
  }
  const out = [];
  let i = 0;
  let j = 0;
  while (i < n && j < m) {
    if (a[i] === b[j]) {
      out.push([" ", a[i]]);
      i++;
      j++;
    } else if (lengths[i + 1][j] >= lengths[i][j + 1]) {
      out.push(["-", a[i++]]);
    } else {
      out.push(["+", b[j++]]);
    }
  }
  while (i < n) out.push(["-", a[i++]]);
  while (j < m) out.push(["+", b[j++]]);
  return out;
}

/** The diff as a `<pre>` of lines classed `diff-add`, `diff-del`, `diff-same`. */
export function diffView(before, after) {
  const classes = { " ": "diff-same", "-": "diff-del", "+": "diff-add" };
  return el(
    "pre",
    { class: "diff", "aria-label": "diff against the parent" },
    lineDiff(before, after).map(([kind, line]) => el("span", { class: classes[kind] }, `${kind} ${line}\n`)),
  );
}
