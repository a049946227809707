//! A program's draw sites in its source, the build that names them to the host, and the
//! fitted numbers written back.
//!
//! [`find_sites`] parses a program (one that was already read and validated) and finds each
//! `bernoulli` and `categorical` call whose probabilities are written in the source
//! ([`sites`]): the sites are numbered in the order of their numbers' place in the source, so
//! the same source always numbers them alike. [`Sites::tagged`] is the *fitting build*'s
//! source: each fittable call becomes `__fit_bernoulli(k, …)` / `__fit_categorical(k, …)`
//! (hidden SDK methods that tell the host "the next choice point is site k" before drawing),
//! nothing else changed, so its choices and lines are the program's. [`Sites::written`] is the
//! same source with only the fitted numbers replaced, byte for byte elsewhere: the fitted
//! program is ordinary source, built, stored, shown and diffed like any other.

mod sites;

use std::ops::Range;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::guest::source::validate::{check_nesting, on_large_stack};

/// The draw a site feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum DrawMethod {
    Bernoulli,
    Categorical,
}

impl DrawMethod {
    fn tagged_name(self) -> &'static str {
        match self {
            DrawMethod::Bernoulli => "__fit_bernoulli",
            DrawMethod::Categorical => "__fit_categorical",
        }
    }
}

/// A place in the source whose numbers one or more draws take as their probabilities.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawSite {
    /// Its number: its place among the sites, in source order.
    pub number: u32,
    pub method: DrawMethod,
    /// Where its numbers start (1-based line and column).
    pub line: usize,
    pub column: usize,
    /// The weights as written (a `bernoulli(p)`'s are `[1 − p, p]`).
    pub weights: Vec<f64>,
    /// The bytes its numbers occupy: one range for a `bernoulli` or a repeated table
    /// (`[x; n]`), one per element of a table.
    pub ranges: Vec<Range<usize>>,
    pub repeat: bool,
    /// The `const` item holding the numbers, when they are not written at the call.
    pub constant: Option<String>,
    /// Its draws: each call's method name and the byte just after its `(`.
    pub draws: Vec<(Range<usize>, usize)>,
}

/// A draw whose probabilities are not the source's numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Unfittable {
    pub method: DrawMethod,
    pub line: usize,
    pub reason: String,
}

/// A program's draw sites, and the draws that cannot be fitted.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sites {
    pub sites: Vec<DrawSite>,
    pub unfittable: Vec<Unfittable>,
}

/// The draw sites of `source` (blocking: it parses on a large-stack thread); `Err` when it does
/// not parse.
pub fn find_sites(source: &str) -> Result<Sites, String> {
    if let Some(rejection) = check_nesting(source) {
        return Err(rejection.message);
    }
    on_large_stack(|| {
        let file =
            syn::parse_file(source).map_err(|e| format!("the source does not parse: {e}"))?;
        let lines = sites::Lines::new(source);
        let (sites, unfittable) = sites::find(&file, &lines);
        Ok(Sites { sites, unfittable })
    })
    .unwrap_or_else(|| Err("the source could not be read".into()))
}

/// A probability as a float literal with `decimals` places, trailing zeros dropped (`0.85`,
/// `0.5`, `1.0`).
pub fn literal(p: f64, decimals: u32) -> String {
    let text = format!("{p:.*}", decimals as usize);
    let trimmed = text.trim_end_matches('0');
    if trimmed.ends_with('.') {
        format!("{trimmed}0")
    } else {
        trimmed.to_string()
    }
}

/// `source` with `edits` (byte range, replacement; not overlapping) applied.
fn apply(source: &str, mut edits: Vec<(Range<usize>, String)>) -> String {
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = source.to_string();
    for (range, text) in edits {
        out.replace_range(range, &text);
    }
    out
}

impl Sites {
    /// The fitting build's source: every site's draws name their site.
    pub fn tagged(&self, source: &str) -> String {
        let mut edits = Vec::new();
        for site in &self.sites {
            for (name, args_start) in &site.draws {
                edits.push((name.clone(), site.method.tagged_name().to_string()));
                edits.push((*args_start..*args_start, format!("{}, ", site.number)));
            }
        }
        apply(source, edits)
    }

    /// `source` with the numbers of the sites in `values` (site number, its probabilities)
    /// written with `decimals` places; every other byte as it was.
    pub fn written(&self, source: &str, values: &[(u32, Vec<f64>)], decimals: u32) -> String {
        let mut edits = Vec::new();
        for (number, probabilities) in values {
            let Some(site) = self.sites.iter().find(|s| s.number == *number) else {
                continue;
            };
            let text = |p: f64| literal(p, decimals);
            match (site.method, site.repeat) {
                (DrawMethod::Bernoulli, _) => {
                    edits.push((site.ranges[0].clone(), text(probabilities[1])));
                }
                (DrawMethod::Categorical, true) => {
                    let all: Vec<String> = probabilities.iter().map(|p| text(*p)).collect();
                    edits.push((site.ranges[0].clone(), format!("[{}]", all.join(", "))));
                }
                (DrawMethod::Categorical, false) => {
                    for (range, p) in site.ranges.iter().zip(probabilities) {
                        edits.push((range.clone(), text(*p)));
                    }
                }
            }
        }
        apply(source, edits)
    }
}

#[cfg(test)]
mod tests;
