// DOM helpers. Every piece of text goes in as a text node, never as HTML: program source, LLM
// replies, domain descriptions and dataset values are untrusted.

const SVG = "http://www.w3.org/2000/svg";

function build(node, attrs, children) {
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key.startsWith("on") && typeof value === "function") {
      node.addEventListener(key.slice(2), value);
    } else if (key === "style") {
      // Through the CSSOM: the policy refuses style attributes set as markup.
      node.style.cssText = value;
    } else if (key === "dataset") {
      Object.assign(node.dataset, value);
    } else {
      node.setAttribute(key, value === true ? "" : String(value));
    }
  }
  for (const child of children.flat(Infinity)) {
    if (child === undefined || child === null || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

/** An HTML element: `el("p", {class: "x"}, "text", other)`. */
export function el(tag, attrs, ...children) {
  return build(document.createElement(tag), attrs, children);
}

/** An SVG element. */
export function svg(tag, attrs, ...children) {
  return build(document.createElementNS(SVG, tag), attrs, children);
}

/** Replaces a node's children. */
export function replace(node, ...children) {
  node.replaceChildren();
  return build(node, {}, children);
}

/** A value in its JSON form, compact (strings unquoted). */
export function show(value) {
  if (typeof value === "string") return value;
  return JSON.stringify(value);
}

/** A probability or coverage as a percentage. */
export function percent(x) {
  return x === null || x === undefined ? "–" : `${(x * 100).toFixed(1)}%`;
}

/** A labelled form field. */
export function field(label, input, name) {
  const error = el("span", { class: "field-error", role: "alert", dataset: { errorFor: name || "" } });
  return el("label", { class: "field" }, el("span", { class: "label" }, label), input, error);
}

/** Shows an API error next to the field it names (`field`), else in `fallback`. */
export function showError(form, error, fallback) {
  for (const node of form.querySelectorAll(".field-error")) node.textContent = "";
  const name = error.field || "";
  const target = [...form.querySelectorAll(".field-error")].find(
    (n) => n.dataset.errorFor && (name === n.dataset.errorFor || name.startsWith(n.dataset.errorFor + ".") || name.startsWith(n.dataset.errorFor + "[")),
  );
  (target || fallback).textContent = error.message;
}

/** Colour of a coverage in [0, 1]: red to green. */
export function coverageColour(coverage) {
  if (coverage === null || coverage === undefined) return "hsl(0, 0%, 75%)";
  return `hsl(${Math.round(coverage * 120)}, 65%, 50%)`;
}
