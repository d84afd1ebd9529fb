//! `twip report DIR`: one self-contained HTML page for a run, comparison or sweep directory.
//!
//! Everything is inline: the style sheet, the figures and the animation (as `data:` URIs), and a
//! tiny script that counts the images that decoded. A Content-Security-Policy forbids every
//! network request, so the page shows the same offline, from a mail attachment or years later.
//! Whatever subset of files the directory has is shown; missing parts are simply left out.

use crate::BadInput;
use crate::cli::ReportArgs;
use crate::output::{base64, write_atomic, write_file};
use anyhow::{Context, Result};
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

mod turning;
mod words;
use words::{cell, key_title, unit};
pub use words::{escape, label, number};

/// `twip report`.
pub fn run(a: ReportArgs) -> Result<()> {
    let out = a.out.clone().unwrap_or_else(|| a.dir.join("report.html"));
    let path = write(&a.dir, &out)?;
    println!("report:       {} (self-contained; open it in a browser)", path.display());
    Ok(())
}

/// Writes the report of `dir` to `out` (creating its folder if missing); returns `out`.
pub fn write(dir: &Path, out: &Path) -> Result<PathBuf> {
    if !dir.is_dir() {
        return Err(BadInput(format!(
            "{}: not a directory (expected a twip output directory)",
            dir.display()
        ))
        .into());
    }
    let html = render_as(dir, out, dir)?;
    write_file(out, html.as_bytes()).with_context(|| format!("writing the report {}", out.display()))?;
    Ok(out.to_path_buf())
}

/// Writes the report of a results folder still being written (`dir`, its staging folder) that
/// will be `shown` once in place.
pub fn write_staged(dir: &Path, shown: &Path) -> Result<()> {
    let out = dir.join("report.html");
    let html = render_as(dir, &out, shown)?;
    write_atomic(&out, html.as_bytes()).with_context(|| format!("writing the report {}", out.display()))
}

/// The keys of a run's summary that measure the approach to the position target: not shown for
/// an open-loop run, which has none.
const TARGET_METRICS: [&str; 4] = ["target", "settling_time", "overshoot", "final_position_error"];

/// Flattens nested objects into `a.b` keys (sorted, as serde_json keeps them).
fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                flatten(&key, v, out);
            }
        }
        other => out.push((prefix.to_string(), other.clone())),
    }
}

/// Keys shown in the header instead of the metrics table.
const PROVENANCE: [&str; 5] = ["name", "command", "twip_version", "overrides", "scenario"];

fn read_json(path: &Path) -> Option<Result<Value, String>> {
    let text = std::fs::read_to_string(path).ok()?;
    Some(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display())))
}

/// The files of `dir` with extension `ext`: the response figure first, then the internals, a
/// spatial run's top view and turning figure, then the rest by name.
fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file() && p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)))
                .collect()
        })
        .unwrap_or_default();
    let rank = |p: &PathBuf| match p.file_stem().and_then(|s| s.to_str()) {
        Some("response") => 0,
        Some("internals") => 1,
        Some("top_view") => 2,
        Some("turning") => 3,
        _ => 4,
    };
    v.sort_by(|a, b| rank(a).cmp(&rank(b)).then_with(|| a.cmp(b)));
    v
}

fn subdirs(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            // Hidden folders are twip's staging areas (or not results at all).
            rd.flatten().map(|e| e.path()).filter(|p| p.is_dir() && !name_of(p).starts_with('.')).collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Width and height from a PNG's IHDR or a GIF's logical screen descriptor.
fn image_size(bytes: &[u8]) -> Option<(u32, u32)> {
    if bytes.len() >= 24 && bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
        return Some((be(16), be(20)));
    }
    if bytes.len() >= 10 && (bytes.starts_with(b"GIF89a") || bytes.starts_with(b"GIF87a")) {
        let le = |i: usize| u32::from(u16::from_le_bytes([bytes[i], bytes[i + 1]]));
        return Some((le(6), le(8)));
    }
    None
}

fn name_of(p: &Path) -> String {
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// An inline `<figure>` of an image file, or a note when it cannot be read.
fn figure(html: &mut String, path: &Path, label: &str, out: &Path) {
    if path == out {
        return;
    }
    let mime = if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gif")) {
        "image/gif"
    } else {
        "image/png"
    };
    match std::fs::read(path) {
        Ok(bytes) if image_size(&bytes).is_some() => {
            let (w, h) = image_size(&bytes).unwrap_or((0, 0));
            let _ = writeln!(
                html,
                "<figure><img src=\"data:{mime};base64,{}\" width=\"{w}\" height=\"{h}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                base64(&bytes),
                escape(label),
                escape(label)
            );
        }
        Ok(_) => {
            let _ =
                writeln!(html, "<p class=\"note\">{}: not a PNG or GIF image; left out.</p>", escape(label));
        }
        Err(e) => {
            let _ = writeln!(
                html,
                "<p class=\"note\">{}: cannot be read ({}).</p>",
                escape(label),
                escape(&e.to_string())
            );
        }
    }
}

/// The order of the known metrics in the table (others follow by name).
const METRIC_ORDER: [&str; 13] = [
    "controller",
    "fell",
    "fall_time",
    "duration",
    "target",
    "settling_time",
    "overshoot",
    "final_position_error",
    "max_abs_theta",
    "peak_abs_tau",
    "rms_tau",
    "control_energy",
    "time_to_upright",
];

fn metrics_table(html: &mut String, summary: &Value) {
    let mut rows = Vec::new();
    flatten("", summary, &mut rows);
    rows.retain(|(k, _)| !PROVENANCE.contains(&k.as_str()));
    // A spatial run's turning metrics have a table of their own.
    rows.retain(|(k, _)| !k.strip_prefix(turning::KEY).is_some_and(|r| r.starts_with('.')));
    let rank = |k: &str| METRIC_ORDER.iter().position(|m| *m == k).unwrap_or(METRIC_ORDER.len());
    rows.sort_by(|a, b| rank(&a.0).cmp(&rank(&b.0)).then_with(|| a.0.cmp(&b.0)));
    // An open-loop run has no position target: no settling, overshoot or position error.
    let kind = summary.get("controller").and_then(Value::as_str);
    let open_loop = kind.is_some_and(|k| !super::outcome::closes_loop(k));
    if open_loop {
        rows.retain(|(k, _)| !TARGET_METRICS.contains(&k.as_str()));
    }
    if rows.is_empty() {
        return;
    }
    if open_loop {
        html.push_str("<p class=\"meta\">Open loop: the torque is fixed in advance, so there is no position target to settle at, overshoot or miss.</p>\n");
    }
    html.push_str("<div class=\"hscroll\"><table class=\"metrics\"><thead><tr><th>metric</th><th>value</th><th>unit</th></tr></thead><tbody>\n");
    for (k, v) in rows {
        let _ = writeln!(
            html,
            "<tr><td{}>{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
            key_title(&k),
            label(&k),
            cell(&v),
            unit(&k)
        );
    }
    html.push_str("</tbody></table></div>\n");
}

/// A table of JSON objects: `rank`, `controller`, the known metrics in [`METRIC_ORDER`], then the
/// other columns in order of first appearance.
fn object_table(html: &mut String, rows: &[Value]) {
    let mut cols: Vec<String> = Vec::new();
    let mut flat_rows = Vec::new();
    for r in rows {
        let mut f = Vec::new();
        flatten("", r, &mut f);
        for (k, _) in &f {
            if !cols.contains(k) {
                cols.push(k.clone());
            }
        }
        flat_rows.push(f);
    }
    // rank, controller, then the metrics in the order of a run's table (the rest as they come).
    let order = |c: &str| match c {
        "rank" => 0,
        _ => 1 + METRIC_ORDER.iter().position(|m| *m == c).unwrap_or(METRIC_ORDER.len()),
    };
    cols.sort_by_key(|c| order(c));
    // As wide as it needs: it scrolls sideways inside the page instead of running off it.
    html.push_str("<div class=\"hscroll\"><table class=\"wide\"><thead><tr>");
    for c in &cols {
        let u = unit(c);
        let _ = write!(
            html,
            "<th{}>{}{}</th>",
            key_title(c),
            label(c),
            if u.is_empty() { String::new() } else { format!(" [{u}]") }
        );
    }
    html.push_str("</tr></thead><tbody>\n");
    for f in &flat_rows {
        html.push_str("<tr>");
        for c in &cols {
            let v = f.iter().find(|(k, _)| k == c).map_or_else(|| "".to_string(), |(_, v)| cell(v));
            let _ = write!(html, "<td class=\"num\">{v}</td>");
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody></table></div>\n");
}

fn csv_preview(html: &mut String, path: &Path, max_rows: usize) {
    let Ok(text) = std::fs::read_to_string(path) else { return };
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let Some(header) = lines.next() else { return };
    let rows: Vec<&str> = lines.collect();
    let _ = writeln!(
        html,
        "<p>{}: {} rows{}.</p>",
        escape(&name_of(path)),
        rows.len(),
        if rows.len() > max_rows { format!(", the first {max_rows} shown") } else { String::new() }
    );
    html.push_str("<div class=\"scroll\"><table class=\"wide\"><thead><tr>");
    for c in header.split(',') {
        let c = c.trim();
        let u = unit(c);
        let u = if u.is_empty() { String::new() } else { format!(" [{u}]") };
        let _ = write!(html, "<th{}>{}{u}</th>", key_title(c), label(c));
    }
    html.push_str("</tr></thead><tbody>\n");
    for r in rows.iter().take(max_rows) {
        html.push_str("<tr>");
        for v in r.split(',') {
            let v = v.trim();
            let shown = v.parse::<f64>().map_or_else(|_| escape(v), number);
            let _ = write!(html, "<td class=\"num\">{shown}</td>");
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody></table></div>\n");
}

const STYLE: &str = "
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;margin:0 auto;max-width:1240px;padding:0 20px 40px;color:#222;background:#fff;line-height:1.45}
header{border-bottom:1px solid #ccc;margin-bottom:8px}
h1{font-size:1.6em;margin:24px 0 4px}
h2{font-size:1.25em;margin:28px 0 8px;border-bottom:1px solid #eee;padding-bottom:4px}
h3{font-size:1.05em;margin:18px 0 6px}
.meta{color:#555;margin:4px 0 14px}
code,pre{font-family:ui-monospace,'DejaVu Sans Mono',Menlo,Consolas,monospace;font-size:0.92em}
pre{background:#f6f6f6;border:1px solid #e2e2e2;padding:10px 12px;overflow:auto}
table{border-collapse:collapse;margin:6px 0 12px}
th,td{border:1px solid #d8d8d8;padding:3px 10px;text-align:left}
th{background:#f2f2f2}
td.num{font-variant-numeric:tabular-nums;text-align:right}
.scroll{overflow:auto;max-height:460px}
.hscroll{overflow-x:auto;max-width:100%}
.hscroll table,.scroll table{margin:0}
table.wide th{white-space:nowrap}
figure{margin:12px 0 22px}
figure img{max-width:100%;height:auto;border:1px solid #e6e6e6}
figcaption{color:#555;font-size:0.9em}
nav a{margin-right:14px}
.note{color:#8a4b00}
footer{color:#777;font-size:0.85em;border-top:1px solid #ddd;margin-top:30px;padding-top:8px}
";

/// Counts the images that decoded and the script errors, into `#twip-check` (shown in the
/// footer; the browser test reads it).
const SCRIPT: &str = "
(function(){var errors=0;window.addEventListener('error',function(){errors++;},true);
window.addEventListener('load',function(){var im=document.images,ok=0;
for(var i=0;i<im.length;i++){if(im[i].complete&&im[i].naturalWidth>0){ok++;}}
var m=document.getElementById('twip-check');m.setAttribute('data-images',String(im.length));
m.setAttribute('data-loaded',String(ok));m.setAttribute('data-errors',String(errors));
m.textContent=ok+' of '+im.length+' images shown.';});})();
";

/// The report's HTML for `dir` (the report file itself, `out`, is skipped if it is inside).
#[cfg(test)]
pub fn render(dir: &Path, out: &Path) -> Result<String> {
    render_as(dir, out, dir)
}

/// `render` of `dir`, naming it `shown`.
fn render_as(dir: &Path, out: &Path, shown: &Path) -> Result<String> {
    let summary = read_json(&dir.join("summary.json"));
    let comparison = read_json(&dir.join("comparison.json"));
    let scenario = std::fs::read_to_string(dir.join("scenario.toml")).ok();
    let runs_csv = dir.join("runs.csv");
    let summary_ok = summary.as_ref().and_then(|s| s.as_ref().ok());
    let is_sweep = summary_ok.is_some_and(|s| s.get("success_rate").is_some());
    let kind = if comparison.is_some() {
        "comparison"
    } else if is_sweep {
        "sweep"
    } else {
        "run"
    };
    let get = |k: &str| summary_ok.and_then(|s| s.get(k)).and_then(Value::as_str).map(str::to_string);
    let title = get("name").unwrap_or_else(|| {
        let n = shown.canonicalize().ok().as_deref().map(name_of).unwrap_or_default();
        if n.is_empty() { shown.display().to_string() } else { n }
    });

    let mut body = String::new();
    let mut nav: Vec<(&str, &str)> = Vec::new();
    let _ = writeln!(body, "<header><h1>{}</h1>", escape(&title));
    let mut meta =
        vec![format!("twip {} report of <code>{}</code>", kind, escape(&shown.display().to_string()))];
    if let Some(v) = get("scenario") {
        meta.push(format!("scenario <code>{}</code>", escape(&v)));
    }
    if let Some(v) = get("twip_version") {
        meta.push(format!("written by twip {}", escape(&v)));
    }
    if let Some(c) = get("command") {
        meta.push(format!("command: <code>{}</code>", escape(&c)));
    }
    let _ = writeln!(body, "<p class=\"meta\">{}</p>", meta.join(" · "));
    if let Some(ov) =
        summary_ok.and_then(|s| s.get("overrides")).and_then(Value::as_array).filter(|a| !a.is_empty())
    {
        let list: Vec<String> =
            ov.iter().map(|v| format!("<code>--set {}</code>", escape(v.as_str().unwrap_or("")))).collect();
        let _ = writeln!(body, "<p class=\"meta\">overrides: {}</p>", list.join(" "));
    }
    body.push_str("<!--NAV--></header>\n");

    match &summary {
        Some(Ok(s)) => {
            nav.push(("summary", if is_sweep { "Sweep summary" } else { "Metrics" }));
            let _ = writeln!(
                body,
                "<section id=\"summary\"><h2>{}</h2>",
                if is_sweep { "Sweep summary" } else { "Metrics" }
            );
            metrics_table(&mut body, s);
            body.push_str("</section>\n");
            let mut table = String::new();
            if turning::table(&mut table, s) {
                nav.push(("turning", "Turning"));
                let _ = writeln!(body, "<section id=\"turning\"><h2>Turning</h2>\n{table}</section>");
            }
        }
        Some(Err(e)) => {
            let _ = writeln!(body, "<p class=\"note\">summary.json could not be read: {}</p>", escape(e));
        }
        None => {}
    }
    match &comparison {
        Some(Ok(Value::Array(rows))) => {
            nav.push(("comparison", "Comparison"));
            body.push_str("<section id=\"comparison\"><h2>Comparison</h2>\n");
            object_table(&mut body, rows);
            body.push_str("</section>\n");
        }
        Some(Ok(_)) => {
            body.push_str("<p class=\"note\">comparison.json is not a list of rows; left out.</p>\n")
        }
        Some(Err(e)) => {
            let _ = writeln!(body, "<p class=\"note\">comparison.json could not be read: {}</p>", escape(e));
        }
        None => {}
    }
    if runs_csv.is_file() {
        nav.push(("runs", "Runs"));
        body.push_str("<section id=\"runs\"><h2>Runs</h2>\n");
        csv_preview(&mut body, &runs_csv, 20);
        body.push_str("</section>\n");
    }

    let pngs = files(dir, "png");
    let gifs = files(dir, "gif");
    let subs: Vec<(PathBuf, Vec<PathBuf>, Vec<PathBuf>)> = subdirs(dir)
        .into_iter()
        .map(|d| {
            let (p, g) = (files(&d, "png"), files(&d, "gif"));
            (d, p, g)
        })
        .filter(|(_, p, g)| !p.is_empty() || !g.is_empty())
        .collect();
    if !pngs.is_empty() || !subs.is_empty() {
        nav.push(("figures", "Figures"));
        body.push_str("<section id=\"figures\"><h2>Figures</h2>\n");
        for p in &pngs {
            figure(&mut body, p, &name_of(p), out);
        }
        for (d, p, g) in &subs {
            let _ = writeln!(body, "<h3>{}</h3>", escape(&name_of(d)));
            for f in p.iter().chain(g) {
                figure(&mut body, f, &format!("{}/{}", name_of(d), name_of(f)), out);
            }
        }
        body.push_str("</section>\n");
    }
    if !gifs.is_empty() {
        nav.push(("animation", "Animation"));
        body.push_str("<section id=\"animation\"><h2>Animation</h2>\n");
        for g in &gifs {
            figure(&mut body, g, &name_of(g), out);
        }
        body.push_str("</section>\n");
    }
    if let Some(text) = &scenario {
        nav.push(("scenario", "Scenario"));
        let _ =
            writeln!(body, "<section id=\"scenario\"><h2>Scenario</h2><pre>{}</pre></section>", escape(text));
    }
    if nav.is_empty() {
        body.push_str("<p class=\"note\">This directory has none of the files twip writes (summary.json, comparison.json, runs.csv, figures, scenario.toml).</p>\n");
    }
    let nav_html = if nav.len() > 1 {
        let links: Vec<String> = nav.iter().map(|(id, t)| format!("<a href=\"#{id}\">{t}</a>")).collect();
        format!("<nav>{}</nav>", links.join(""))
    } else {
        String::new()
    };
    let body = body.replacen("<!--NAV-->", &nav_html, 1);

    let mut html = String::with_capacity(body.len() + 4096);
    html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    html.push_str("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n");
    html.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    let _ = writeln!(html, "<title>twip: {}</title>", escape(&title));
    let _ = writeln!(html, "<style>{STYLE}</style>\n<script>{SCRIPT}</script>\n</head>\n<body>");
    html.push_str(&body);
    let _ = writeln!(
        html,
        "<footer>Report by twip {} · self-contained: no network requests · <span id=\"twip-check\"></span></footer>\n</body>\n</html>",
        env!("CARGO_PKG_VERSION")
    );
    Ok(html)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
        assert_eq!(base64(&[0xff, 0xfe, 0x00]), "//4A");
    }

    #[test]
    fn numbers_and_escapes() {
        assert_eq!(number(20.0), "20");
        assert_eq!(number(0.12668009030994573), "0.12668");
        assert_eq!(number(12.167), "12.167");
        assert_eq!(number(6.576797616197894e-5), "6.5768e-5");
        assert_eq!(escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
    }

    #[test]
    fn metric_names_are_words() {
        assert_eq!(label("settling_time"), "settling time (1 cm band)");
        assert_eq!(label("final_state.theta_dot"), "final dθ/dt");
        assert_eq!(label("metrics.rms_tau.p95"), "RMS τ, 95th percentile");
        assert_eq!(label("success_interval_95"), "success rate, 95 % interval");
        // A scenario key (a varied parameter) stays as written.
        assert_eq!(label("plant.body_mass"), "<code>plant.body_mass</code>");
        assert_eq!(unit("metrics.settling_time.mean"), "s");
        assert_eq!(unit("metrics.settling_time.n"), "");
        // No summary key twip writes shows as a snake_case key.
        let sc = twip_sim::Scenario::from_toml_str("[simulation]\nduration = 0.01\n", "test", &[]).unwrap();
        let s = serde_json::to_value(twip_sim::run_scenario(&sc, false).unwrap().summary).unwrap();
        let mut rows = Vec::new();
        flatten("", &s, &mut rows);
        for (k, _) in rows {
            assert!(!label(&k).contains('_'), "{k}: {}", label(&k));
        }
    }

    #[test]
    fn an_open_loop_run_reports_no_target_metrics() {
        let summary = |kind: &str| {
            serde_json::json!({"controller": kind, "fell": false, "max_abs_theta": 0.9, "target": 10.0,
                "settling_time": null, "overshoot": 0.0, "final_position_error": 9.83})
        };
        let mut html = String::new();
        metrics_table(&mut html, &summary("open_loop"));
        assert!(html.contains("max |θ|") && html.contains("Open loop"), "{html}");
        for gone in ["position target", "settling", "overshoot", "position error", "9.83"] {
            assert!(!html.contains(&format!(">{gone}")), "{gone}: {html}");
        }
        let mut html = String::new();
        metrics_table(&mut html, &summary("lqr"));
        assert!(
            html.contains(">final position error<") && html.contains(">9.83<") && !html.contains("Open loop")
        );
    }

    #[test]
    fn an_empty_directory_gives_a_page_that_says_so() {
        let dir = std::env::temp_dir().join(format!("twip-report-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let html = render(&dir, &dir.join("report.html")).unwrap();
        assert!(html.contains("none of the files twip writes"));
        std::fs::write(dir.join("summary.json"), "{not json").unwrap();
        std::fs::write(
            dir.join("comparison.json"),
            "[{\"controller\":\"a\",\"rms_tau\":0.5},{\"controller\":\"b\",\"x\":1}]",
        )
        .unwrap();
        let html = render(&dir, &dir.join("report.html")).unwrap();
        assert!(html.contains("summary.json could not be read"));
        assert!(
            html.contains("<th>controller</th><th title=\"rms_tau\">RMS τ [N·m]</th><th>x</th>"),
            "{html}"
        );
        // Wide tables scroll sideways.
        assert!(html.contains("<div class=\"hscroll\"><table class=\"wide\">"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
