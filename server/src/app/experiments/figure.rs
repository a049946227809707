//! The paper's results figure as SVG text: one group of bars per domain, one bar per method
//! (its mean normalized discounted return), standard-error whiskers, a legend and labelled axes.
//! The title names the grid; the caption the proposer, the seeds and episodes, and what a bar
//! and a whisker are; a method whose answers were hand-written or replayed says so in the
//! legend. The domain labels hang below the plot area, and the picture's height is fitted to
//! the longest label, the caption and the legend (a browser test measures both). Pure: a
//! [`ResultsDocument`] in, a string out.

use std::fmt::Write;

use super::results::{ResultsDocument, SummaryRow};
use super::spec::Method;

/// The lowest normalized return the axis shows.
const FLOOR: f64 = -1.0;

/// How far the domain labels are turned, in degrees.
const LABEL_ANGLE: f64 = 30.0;

/// A wide mean advance of a 12 px sans-serif character, for fitting the labels.
const LABEL_ADVANCE: f64 = 7.2;

/// The caption's lines: who proposed, which seeds and episodes, what a bar and a whisker are.
fn caption(doc: &ResultsDocument) -> Vec<String> {
    let seeds = match doc.seeds {
        0 => "no learning seeds".to_string(),
        1 => "learning seed 0".to_string(),
        n => format!("learning seeds 0–{}", n - 1),
    };
    vec![
        format!("proposer: {}", doc.proposer_label),
        format!(
            "{seeds}, {} episode{} each; a bar is a method's mean over its episodes, its whisker ± one standard error.",
            doc.episodes_per_seed,
            if doc.episodes_per_seed == 1 { "" } else { "s" },
        ),
        format!(
            "The oracle's mean is 1 on every domain; a mean below {FLOOR} is cut at the axis and written on its bar."
        ),
    ]
}

/// A colour per method (the Okabe–Ito palette, with greys for the oracle and random).
fn colour(method: Method) -> &'static str {
    match method {
        Method::Oracle => "#4d4d4d",
        Method::Ours => "#0072b2",
        Method::OursFitted => "#88ccee",
        Method::OursOffline => "#56b4e9",
        Method::OursOnline => "#009e73",
        Method::OursObservations => "#332288",
        Method::UniformPrior => "#f0e442",
        Method::Tabular => "#e69f00",
        Method::BehaviorCloning => "#cc79a7",
        Method::DirectLlm => "#d55e00",
        Method::Random => "#b3b3b3",
    }
}

/// `text` safe inside SVG text and attributes.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A tick step that gives about five to ten ticks over `span`.
fn tick_step(span: f64) -> f64 {
    [
        0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 50.0, 100.0,
    ]
    .into_iter()
    .find(|s| span / s <= 10.0)
    .unwrap_or(span / 10.0)
}

/// What the figure shows and where: the bars, domains and methods drawn, and the geometry, in
/// pixels, that fits them.
struct Layout<'a> {
    /// The summary rows with a normalized mean, one bar each.
    bars: Vec<&'a SummaryRow>,
    /// The domains drawn, in the grid's order.
    domains: Vec<&'a str>,
    /// The methods drawn, in [`Method::ALL`]'s order.
    methods: Vec<Method>,
    /// The grid's domains left out (no positive oracle mean).
    skipped: Vec<&'a str>,
    caption: Vec<String>,
    gap: f64,
    group_w: f64,
    bar_w: f64,
    left: f64,
    top: f64,
    plot_w: f64,
    plot_h: f64,
    plot_bottom: f64,
    label_y: f64,
    axis_title_y: f64,
    caption_y: f64,
    width: f64,
    height: f64,
    /// The value axis: its lowest and highest values and its tick step.
    lo: f64,
    hi: f64,
    step: f64,
}

impl<'a> Layout<'a> {
    /// The layout of `doc`'s summary: what is drawn, then the sizes that fit it.
    fn of(doc: &'a ResultsDocument) -> Layout<'a> {
        let bars: Vec<&SummaryRow> = doc
            .summary
            .iter()
            .filter(|s| s.mean_normalized_return.is_some())
            .collect();
        let mut domains: Vec<&str> = Vec::new();
        for dm in &doc.grid {
            if bars.iter().any(|b| b.domain == dm.domain) {
                domains.push(&dm.domain);
            }
        }
        let methods: Vec<Method> = Method::ALL
            .into_iter()
            .filter(|m| bars.iter().any(|b| b.method == *m))
            .collect();
        let skipped: Vec<&str> = doc
            .grid
            .iter()
            .map(|d| d.domain.as_str())
            .filter(|d| !domains.contains(d))
            .collect();

        let gap = 22.0;
        let groups = domains.len().max(1) as f64;
        let per_group = methods.len().max(1) as f64;
        // Wide enough for the title even with one or two domains; bars widen to fill it.
        let plot_w = ((per_group * 14.0 + gap) * groups).max(480.0);
        let group_w = plot_w / groups;
        let bar_w = ((group_w - gap) / per_group).min(26.0);
        // The domain labels hang below the plot, rotated 30°, their ends under their groups: the
        // longest one sets how far down (and, for the first group, how far left) they reach, with
        // a generous mean advance so the estimate errs wide.
        let longest =
            domains.iter().map(|d| d.chars().count()).max().unwrap_or(0) as f64 * LABEL_ADVANCE;
        let (sin, cos) = (
            LABEL_ANGLE.to_radians().sin(),
            LABEL_ANGLE.to_radians().cos(),
        );
        let left = (longest * cos - group_w / 2.0 + 12.0).max(78.0);
        let (top, plot_h) = (40.0, 300.0);
        let plot_bottom = top + plot_h;
        let label_y = plot_bottom + 16.0;
        let axis_title_y = label_y + longest * sin + 12.0 * cos + 18.0;
        let caption_y = axis_title_y + 24.0;
        let caption = caption(doc);
        let legend_w = 230.0;
        let width = left + plot_w + 24.0 + legend_w;
        let note = if skipped.is_empty() { 0.0 } else { 20.0 };
        let legend_bottom = top + 24.0 + methods.len() as f64 * 20.0 + note;
        let caption_bottom = caption_y + 16.0 * (caption.len() - 1) as f64;
        // Fitted to what it holds: the caption's last line, or the legend if it is longer.
        let height = caption_bottom.max(legend_bottom) + 12.0;
        let (lo, hi, step) = value_axis(&bars);
        Layout {
            bars,
            domains,
            methods,
            skipped,
            caption,
            gap,
            group_w,
            bar_w,
            left,
            top,
            plot_w,
            plot_h,
            plot_bottom,
            label_y,
            axis_title_y,
            caption_y,
            width,
            height,
            lo,
            hi,
            step,
        }
    }

    /// The height in the picture of the value `v` (cut at the axis's floor).
    fn y(&self, v: f64) -> f64 {
        self.top + self.plot_h * (self.hi - v.max(self.lo)) / (self.hi - self.lo)
    }
}

/// The value axis for `bars`, as its lowest and highest values and its tick step: from the
/// lowest whisker (or 0) to the highest (or 1), rounded out to whole steps. Below the floor (a
/// return far worse than nothing, as RockSample's penalties give) a bar is cut at the axis and
/// its value written beside it, so one domain does not flatten the rest.
fn value_axis(bars: &[&SummaryRow]) -> (f64, f64, f64) {
    let lo = bars
        .iter()
        .map(|b| b.mean_normalized_return.unwrap_or(0.0) - b.standard_error.unwrap_or(0.0))
        .fold(0.0_f64, f64::min)
        .max(FLOOR);
    let hi = bars
        .iter()
        .map(|b| b.mean_normalized_return.unwrap_or(0.0) + b.standard_error.unwrap_or(0.0))
        .fold(1.0_f64, f64::max);
    let step = tick_step(hi - lo);
    let lo = (lo / step).floor() * step;
    let hi = ((hi * 1.02) / step).ceil() * step;
    (lo, hi, step)
}

/// The figure of `doc`'s summary. Bars exist for every (domain, method) with a normalized mean;
/// a domain whose oracle has no positive mean is left out (and the caption says so).
pub fn render(doc: &ResultsDocument) -> String {
    let layout = Layout::of(doc);
    let mut svg = String::new();
    draw_frame(&mut svg, doc, &layout);
    draw_value_axis(&mut svg, &layout);
    for (g, domain) in layout.domains.iter().enumerate() {
        draw_group(&mut svg, &layout, g, domain);
    }
    draw_caption(&mut svg, &layout);
    draw_legend(&mut svg, doc, &layout);
    svg.push_str("</svg>\n");
    svg
}

/// The picture's opening tag, its `<title>`, the white ground and the title line.
fn draw_frame(svg: &mut String, doc: &ResultsDocument, layout: &Layout) {
    let Layout {
        width,
        height,
        left,
        ..
    } = *layout;
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#
    );
    let title = format!(
        "Discounted return normalized by the oracle's, {} learning seed{} × {} episode{}",
        doc.seeds,
        if doc.seeds == 1 { "" } else { "s" },
        doc.episodes_per_seed,
        if doc.episodes_per_seed == 1 { "" } else { "s" },
    );
    let _ = writeln!(
        svg,
        "<title>{} (proposer: {})</title>",
        escape(&title),
        escape(&doc.proposer_label)
    );
    let _ = writeln!(
        svg,
        r#"<rect x="0" y="0" width="{width:.0}" height="{height:.0}" fill="white"/>"#
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="24" font-size="15" font-weight="bold">{}</text>"#,
        left,
        escape(&title)
    );
}

/// The grid lines with their ticks, the y axis, the (invisible) plot area and the axis title.
fn draw_value_axis(svg: &mut String, layout: &Layout) {
    let Layout {
        left,
        top,
        plot_w,
        plot_h,
        plot_bottom,
        lo,
        hi,
        step,
        ..
    } = *layout;
    let mut v = lo;
    while v <= hi + step / 2.0 {
        let yy = layout.y(v);
        let stroke = if v.abs() < step / 1e6 { "#333" } else { "#ddd" };
        let _ = writeln!(
            svg,
            r#"<line x1="{left:.1}" y1="{yy:.1}" x2="{:.1}" y2="{yy:.1}" stroke="{stroke}" stroke-width="1"/>"#,
            left + plot_w
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            left - 6.0,
            yy + 4.0,
            format_tick(v, step)
        );
        v += step;
    }
    let _ = writeln!(
        svg,
        r##"<line x1="{left:.1}" y1="{top:.1}" x2="{left:.1}" y2="{plot_bottom:.1}" stroke="#333"/>"##,
    );
    // The plot area, invisible: what the labels must stay outside of (a browser test checks).
    let _ = writeln!(
        svg,
        r#"<rect class="plot-area" x="{left:.1}" y="{top:.1}" width="{plot_w:.1}" height="{plot_h:.1}" fill="none"/>"#,
    );
    let _ = writeln!(
        svg,
        r#"<text class="y-label" transform="translate(22 {:.1}) rotate(-90)" text-anchor="middle">normalized discounted return (mean ± s.e.)</text>"#,
        top + plot_h / 2.0
    );
}

/// The `g`-th domain's group: its bars, centred in the group, and its label below the plot.
fn draw_group(svg: &mut String, layout: &Layout, g: usize, domain: &str) {
    let Layout {
        left,
        group_w,
        gap,
        bar_w,
        label_y,
        ..
    } = *layout;
    let group_x = left + g as f64 * group_w + gap / 2.0;
    let present: Vec<Method> = layout
        .methods
        .iter()
        .copied()
        .filter(|m| {
            layout
                .bars
                .iter()
                .any(|b| b.domain == *domain && b.method == *m)
        })
        .collect();
    let offset = (group_w - gap - present.len() as f64 * bar_w) / 2.0;
    for (i, method) in present.iter().enumerate() {
        let bar = layout
            .bars
            .iter()
            .find(|b| b.domain == *domain && b.method == *method)
            .expect("present");
        let x = group_x + offset + i as f64 * bar_w;
        draw_bar(svg, layout, bar, x);
    }
    let label_x = left + (g as f64 + 0.5) * group_w;
    let _ = writeln!(
        svg,
        r#"<text class="x-label" transform="translate({label_x:.1} {label_y:.1}) rotate(-{LABEL_ANGLE})" text-anchor="end">{}</text>"#,
        escape(domain)
    );
}

/// One bar at `x`, with its value written on it if it is cut at the floor and its whisker if it
/// has a positive standard error.
fn draw_bar(svg: &mut String, layout: &Layout, bar: &SummaryRow, x: f64) {
    let Layout { bar_w, lo, .. } = *layout;
    let method = bar.method;
    let mean = bar.mean_normalized_return.unwrap_or(0.0);
    let (y0, y1) = (layout.y(0.0), layout.y(mean));
    let _ = writeln!(
        svg,
        r#"<rect class="bar" data-domain="{}" data-method="{}" x="{x:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{}"><title>{} / {}: {:.3}{} ({} episodes, success {:.0}%)</title></rect>"#,
        escape(&bar.domain),
        method.name(),
        y0.min(y1),
        bar_w - 2.0,
        (y0 - y1).abs().max(1.5),
        colour(method),
        escape(&bar.domain),
        method.name(),
        mean,
        bar.standard_error
            .map(|s| format!(" ± {s:.3}"))
            .unwrap_or_default(),
        bar.episodes,
        100.0 * bar.success_rate
    );
    if mean < lo {
        let _ = writeln!(
            svg,
            r#"<text class="cut" transform="translate({:.1} {:.1}) rotate(-90)" font-size="9" text-anchor="start">{mean:.2}</text>"#,
            x + bar_w / 2.0 + 2.0,
            layout.y(lo) - 3.0,
        );
    }
    if let Some(se) = bar.standard_error.filter(|s| *s > 0.0) {
        let cx = x + (bar_w - 2.0) / 2.0;
        let (ya, yb) = (layout.y(mean - se), layout.y(mean + se));
        let _ = writeln!(
            svg,
            r##"<g class="whisker" stroke="#222" stroke-width="1"><line x1="{cx:.1}" y1="{ya:.1}" x2="{cx:.1}" y2="{yb:.1}"/><line x1="{:.1}" y1="{ya:.1}" x2="{:.1}" y2="{ya:.1}"/><line x1="{:.1}" y1="{yb:.1}" x2="{:.1}" y2="{yb:.1}"/></g>"##,
            cx - 3.0,
            cx + 3.0,
            cx - 3.0,
            cx + 3.0
        );
    }
}

/// The x axis's title and the caption's lines below it.
fn draw_caption(svg: &mut String, layout: &Layout) {
    let Layout {
        left,
        plot_w,
        axis_title_y,
        caption_y,
        ..
    } = *layout;
    let _ = writeln!(
        svg,
        r#"<text class="x-title" x="{:.1}" y="{axis_title_y:.1}" text-anchor="middle">domain</text>"#,
        left + plot_w / 2.0,
    );
    for (i, line) in layout.caption.iter().enumerate() {
        let class = if i == 0 {
            "caption proposer"
        } else {
            "caption"
        };
        let _ = writeln!(
            svg,
            r#"<text class="{class}" x="{left:.1}" y="{:.1}" font-size="11">{}</text>"#,
            caption_y + 16.0 * i as f64,
            escape(line)
        );
    }
}

/// The legend right of the plot: a swatch per method (a method whose answers were hand-written
/// or replayed says so), and the domains left out, if any.
fn draw_legend(svg: &mut String, doc: &ResultsDocument, layout: &Layout) {
    let Layout {
        left, plot_w, top, ..
    } = *layout;
    let legend_x = left + plot_w + 24.0;
    let mark = match doc.proposer.as_str() {
        "scripted" => " (scripted replies)",
        "replay" if doc.proposer_label.contains("scripted") => " (replayed scripted replies)",
        "replay" => " (replayed)",
        _ => "",
    };
    let _ = writeln!(
        svg,
        r#"<text x="{legend_x:.1}" y="{:.1}" font-weight="bold">method</text>"#,
        top + 4.0
    );
    for (i, method) in layout.methods.iter().enumerate() {
        let yy = top + 14.0 + i as f64 * 20.0;
        let label = if method.needs_proposer() {
            format!("{}{mark}", method.name())
        } else {
            method.name().to_string()
        };
        let _ = writeln!(
            svg,
            r#"<g class="legend-entry"><rect x="{legend_x:.1}" y="{yy:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text></g>"#,
            colour(*method),
            legend_x + 18.0,
            yy + 10.5,
            escape(&label)
        );
    }
    if !layout.skipped.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text x="{legend_x:.1}" y="{:.1}" font-size="10">not shown (no positive oracle mean): {}</text>"#,
            top + 24.0 + layout.methods.len() as f64 * 20.0,
            escape(&layout.skipped.join(", "))
        );
    }
}

fn format_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else if step >= 0.1 && (step * 10.0).fract().abs() < 1e-9 {
        1
    } else {
        2
    };
    let v = if v.abs() < step / 1e6 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::experiments::results::SummaryRow;
    use crate::app::experiments::spec::DomainMethods;

    fn row(domain: &str, method: Method, mean: f64) -> SummaryRow {
        SummaryRow {
            domain: domain.into(),
            method,
            mean_normalized_return: Some(mean),
            standard_error: Some(0.1),
            success_rate: 1.0,
            episodes: 4,
            mean_discounted_return: mean,
            random_actions: 0,
            failures: 0,
        }
    }

    #[test]
    fn one_bar_per_domain_and_method_with_a_legend_naming_scripted_replies() {
        let doc = ResultsDocument {
            experiment_id: "e".into(),
            state: crate::app::learn::RunState::Succeeded,
            proposer: "scripted".into(),
            proposer_label: "hand-written (scripted)".into(),
            grid: vec![
                DomainMethods {
                    domain: "tiger".into(),
                    methods: vec![Method::Oracle, Method::Ours, Method::Random],
                },
                DomainMethods {
                    domain: "a<b".into(),
                    methods: vec![Method::Oracle, Method::Ours],
                },
            ],
            seeds: 2,
            episodes_per_seed: 2,
            normalizers: vec![],
            model_sets: Default::default(),
            episodes: vec![],
            summary: vec![
                row("tiger", Method::Oracle, 1.0),
                row("tiger", Method::Ours, 0.8),
                row("tiger", Method::Random, -0.3),
                row("a<b", Method::Oracle, 1.0),
                row("a<b", Method::Ours, 1.4),
            ],
            nodes: vec![],
            coverage: vec![],
            episode_time: vec![],
            tables: vec![],
            learning_time: vec![],
        };
        let svg = render(&doc);
        assert_eq!(svg.matches(r#"class="bar""#).count(), 5);
        assert_eq!(svg.matches(r#"class="whisker""#).count(), 5);
        assert!(svg.contains("ours (scripted replies)"));
        assert!(svg.contains("proposer: hand-written (scripted)"));
        assert!(svg.contains("a&lt;b"));
        assert!(!svg.contains("a<b"));
        assert!(svg.contains("normalized discounted return"));
    }
}
