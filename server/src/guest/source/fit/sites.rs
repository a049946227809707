//! Finding a program's draw sites: every `x.bernoulli(p)` and `x.categorical(w)` call, and the
//! numbers it draws with when they are written in the source: `p` a constant expression of
//! literals (`0.85`, `1.0 - 0.15`, `(1.0 / 3.0)`), `w` a literal table (`&[0.2, 0.8]`,
//! `&vec![…]`, `&[0.25; 4]`), or either a `const` item holding them that only draws use. A call
//! whose numbers depend on the program's variables is reported as not fittable, with why.

use std::collections::HashMap;
use std::ops::Range;

use proc_macro2::LineColumn;
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::visit::Visit;

use super::{DrawMethod, DrawSite, Unfittable};

/// Byte offsets of line starts, for proc-macro2's (line, column in characters).
pub(super) struct Lines<'a> {
    code: &'a str,
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    pub(super) fn new(code: &'a str) -> Lines<'a> {
        let mut starts = vec![0];
        starts.extend(code.match_indices('\n').map(|(i, _)| i + 1));
        Lines { code, starts }
    }

    pub(super) fn offset(&self, at: LineColumn) -> usize {
        let start = self
            .starts
            .get(at.line.saturating_sub(1))
            .copied()
            .unwrap_or(self.code.len());
        self.code[start..]
            .char_indices()
            .nth(at.column)
            .map_or(self.code.len(), |(i, _)| start + i)
    }

    pub(super) fn range(&self, span: proc_macro2::Span) -> Range<usize> {
        self.offset(span.start())..self.offset(span.end())
    }
}

/// A draw call as written.
struct Call<'ast> {
    method: DrawMethod,
    /// The method's name (replaced in the fitting build).
    name: Range<usize>,
    /// Just after the call's `(` (where the fitting build inserts the site).
    args_start: usize,
    arg: &'ast syn::Expr,
    line: usize,
}

/// What the walk collects: the draw calls, the `const` items by name, and every use of a
/// single-identifier path by name.
#[derive(Default)]
struct Walk<'ast> {
    calls: Vec<Call<'ast>>,
    consts: HashMap<String, Vec<&'ast syn::ItemConst>>,
    uses: HashMap<String, usize>,
    lines: Option<&'ast Lines<'ast>>,
}

impl<'ast> Visit<'ast> for Walk<'ast> {
    fn visit_expr_method_call(&mut self, call: &'ast syn::ExprMethodCall) {
        let method = match call.method.to_string().as_str() {
            "bernoulli" => Some(DrawMethod::Bernoulli),
            "categorical" => Some(DrawMethod::Categorical),
            _ => None,
        };
        if let (Some(method), Some(lines), 1, None) =
            (method, self.lines, call.args.len(), &call.turbofish)
        {
            self.calls.push(Call {
                method,
                name: lines.range(call.method.span()),
                args_start: lines.offset(call.paren_token.span.open().end()),
                arg: &call.args[0],
                line: call.method.span().start().line,
            });
        }
        syn::visit::visit_expr_method_call(self, call);
    }

    fn visit_item_const(&mut self, item: &'ast syn::ItemConst) {
        self.consts
            .entry(item.ident.to_string())
            .or_default()
            .push(item);
        syn::visit::visit_item_const(self, item);
    }

    fn visit_expr_path(&mut self, path: &'ast syn::ExprPath) {
        if let Some(ident) = path.path.get_ident() {
            *self.uses.entry(ident.to_string()).or_insert(0) += 1;
        }
        syn::visit::visit_expr_path(self, path);
    }
}

/// The value of a constant expression of float literals (`+ - * /`, unary minus, parentheses,
/// an integer literal cast `as f64`).
fn constant(expr: &syn::Expr) -> Option<f64> {
    match expr {
        syn::Expr::Lit(lit) => match &lit.lit {
            syn::Lit::Float(f) if matches!(f.suffix(), "" | "f64") => f.base10_parse().ok(),
            _ => None,
        },
        syn::Expr::Paren(p) => constant(&p.expr),
        syn::Expr::Group(g) => constant(&g.expr),
        syn::Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => constant(&u.expr).map(|v| -v),
        syn::Expr::Cast(c) if matches!(&*c.ty, syn::Type::Path(t) if t.path.is_ident("f64")) => {
            match &*c.expr {
                syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Int(i),
                    ..
                }) => i.base10_parse::<i64>().ok().map(|v| v as f64),
                other => constant(other),
            }
        }
        syn::Expr::Binary(b) => {
            let (l, r) = (constant(&b.left)?, constant(&b.right)?);
            match b.op {
                syn::BinOp::Add(_) => Some(l + r),
                syn::BinOp::Sub(_) => Some(l - r),
                syn::BinOp::Mul(_) => Some(l * r),
                syn::BinOp::Div(_) => Some(l / r),
                _ => None,
            }
        }
        _ => None,
    }
    .filter(|v: &f64| v.is_finite())
}

/// Where a site's numbers are and what they are.
struct Numbers {
    weights: Vec<f64>,
    ranges: Vec<Range<usize>>,
    repeat: bool,
    start: LineColumn,
    constant: Option<String>,
}

/// A table's elements: `[a, b]`, `&[a, b]`, `vec![a, b]`, `&vec![a, b]`, `[a; n]`.
fn table(expr: &syn::Expr, lines: &Lines) -> Option<Numbers> {
    let start = expr.span().start();
    match expr {
        syn::Expr::Reference(r) if r.mutability.is_none() => table(&r.expr, lines),
        syn::Expr::Paren(p) => table(&p.expr, lines),
        syn::Expr::Array(a) => elements(a.elems.iter(), lines, start),
        syn::Expr::Macro(m) if m.mac.path.is_ident("vec") => {
            if let Ok(r) = m.mac.parse_body::<syn::ExprRepeat>() {
                let range = lines.range(m.mac.delimiter.span().join());
                return repeat(&r.expr, &r.len, range, start);
            }
            let parser = Punctuated::<syn::Expr, syn::Token![,]>::parse_terminated;
            let elems = m.mac.parse_body_with(parser).ok()?;
            elements(elems.iter(), lines, start)
        }
        syn::Expr::Repeat(r) => repeat(&r.expr, &r.len, lines.range(r.span()), start),
        _ => None,
    }
}

fn elements<'e>(
    elems: impl Iterator<Item = &'e syn::Expr>,
    lines: &Lines,
    start: LineColumn,
) -> Option<Numbers> {
    let (mut weights, mut ranges) = (Vec::new(), Vec::new());
    for e in elems {
        weights.push(constant(e)?);
        ranges.push(lines.range(e.span()));
    }
    Some(Numbers {
        weights,
        ranges,
        repeat: false,
        start,
        constant: None,
    })
}

fn repeat(
    expr: &syn::Expr,
    len: &syn::Expr,
    range: Range<usize>,
    start: LineColumn,
) -> Option<Numbers> {
    let value = constant(expr)?;
    let syn::Expr::Lit(syn::ExprLit {
        lit: syn::Lit::Int(n),
        ..
    }) = len
    else {
        return None;
    };
    let n: usize = n.base10_parse().ok().filter(|n| (1..=64).contains(n))?;
    Some(Numbers {
        weights: vec![value; n],
        ranges: vec![range],
        repeat: true,
        start,
        constant: None,
    })
}

/// The numbers a call draws with, or why they are not the source's.
fn numbers(call: &Call, walk: &Walk, lines: &Lines) -> Result<Numbers, String> {
    let direct = |expr: &syn::Expr| match call.method {
        DrawMethod::Bernoulli => constant(expr).map(|p| Numbers {
            weights: vec![1.0 - p, p],
            ranges: vec![lines.range(expr.span())],
            repeat: false,
            start: expr.span().start(),
            constant: None,
        }),
        DrawMethod::Categorical => table(expr, lines),
    };
    if let Some(numbers) = direct(call.arg) {
        return Ok(numbers);
    }
    let named = match call.arg {
        syn::Expr::Reference(r) => &*r.expr,
        other => other,
    };
    let Some(name) = (match named {
        syn::Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
        _ => None,
    }) else {
        return Err(match call.method {
            DrawMethod::Bernoulli => "its probability is computed by the program (not a literal)",
            DrawMethod::Categorical => {
                "its weights are computed by the program (not a literal table)"
            }
        }
        .into());
    };
    match walk.consts.get(&name).map(Vec::as_slice) {
        Some([item]) => {
            let mut numbers = direct(&item.expr).ok_or_else(|| {
                format!("the constant `{name}` is not a table of literals or a literal")
            })?;
            numbers.constant = Some(name);
            Ok(numbers)
        }
        Some(_) => Err(format!("more than one constant is named `{name}`")),
        None => Err(format!(
            "`{name}` is a variable, not a constant of literals"
        )),
    }
}

/// The draw sites of a parsed file and the draws that are not fittable.
pub(super) fn find(file: &syn::File, lines: &Lines) -> (Vec<DrawSite>, Vec<Unfittable>) {
    let mut walk = Walk {
        lines: Some(lines),
        ..Walk::default()
    };
    walk.visit_file(file);
    let mut sites: Vec<DrawSite> = Vec::new();
    let mut unfittable = Vec::new();
    // A constant's draws: it is fittable only when draws are its only uses.
    let mut const_draws: HashMap<String, usize> = HashMap::new();
    let mut found = Vec::new();
    for call in &walk.calls {
        match numbers(call, &walk, lines) {
            Ok(numbers) => {
                if let Some(name) = &numbers.constant {
                    *const_draws.entry(name.clone()).or_insert(0) += 1;
                }
                found.push((call, numbers));
            }
            Err(reason) => unfittable.push(Unfittable {
                method: call.method,
                line: call.line,
                reason,
            }),
        }
    }
    for (call, numbers) in found {
        let reason = site_problem(&numbers, call.method, &walk, &const_draws);
        if let Some(reason) = reason {
            unfittable.push(Unfittable {
                method: call.method,
                line: call.line,
                reason,
            });
            continue;
        }
        let at = numbers.start;
        let draw = (call.name.clone(), call.args_start);
        match sites.iter_mut().find(|s| s.ranges == numbers.ranges) {
            Some(site) => site.draws.push(draw),
            None => sites.push(DrawSite {
                number: 0,
                method: call.method,
                line: at.line,
                column: at.column + 1,
                weights: numbers.weights,
                ranges: numbers.ranges,
                repeat: numbers.repeat,
                constant: numbers.constant,
                draws: vec![draw],
            }),
        }
    }
    sites.sort_by_key(|s| s.ranges[0].start);
    for (i, site) in sites.iter_mut().enumerate() {
        site.number = i as u32;
    }
    unfittable.sort_by_key(|u| u.line);
    (sites, unfittable)
}

/// Why found numbers cannot be fitted: weights a draw would refuse, a single alternative, a
/// constant used elsewhere too, or a table shared by two kinds of draw.
fn site_problem(
    numbers: &Numbers,
    method: DrawMethod,
    walk: &Walk,
    const_draws: &HashMap<String, usize>,
) -> Option<String> {
    let w = &numbers.weights;
    if w.iter().any(|x| !(x.is_finite() && *x >= 0.0)) || w.iter().sum::<f64>() <= 0.0 {
        return Some(format!("its weights {w:?} are not a distribution"));
    }
    if method == DrawMethod::Bernoulli && w[1] > 1.0 {
        return Some(format!("its probability {} is above 1", w[1]));
    }
    if w.iter().filter(|x| **x > 0.0).count() < 2 {
        return Some("it has a single possible alternative: there is nothing to fit".into());
    }
    if let Some(name) = &numbers.constant {
        let uses = walk.uses.get(name).copied().unwrap_or(0);
        if uses != const_draws.get(name).copied().unwrap_or(0) {
            return Some(format!(
                "the constant `{name}` is also used outside a draw, so fitting it would change more"
            ));
        }
    }
    None
}
