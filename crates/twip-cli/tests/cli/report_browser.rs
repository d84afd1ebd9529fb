//! The report in a real browser: headless Chromium loads it with every host unresolvable, and
//! the page must show every image, log no console message, request nothing from the network and
//! render to a non-blank screenshot.
//!
//! Without /usr/bin/chromium the test says so on the real standard error (`SKIPPED ...`, shown in
//! the normal `cargo test` output) and passes, except under CI (`CI=true`, as `.ci/run` runs),
//! where Chromium is installed by `.ci/run` and its absence is a failure.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const CHROMIUM: &str = "/usr/bin/chromium";

/// `Some(path)` when Chromium is there; `None` (after saying so) when the test is to be skipped.
fn chromium() -> Option<PathBuf> {
    let p = PathBuf::from(CHROMIUM);
    if p.exists() {
        return Some(p);
    }
    skip_or_fail(
        "report_browser",
        &format!("{CHROMIUM} not found (install the Debian package `chromium`; .ci/run does)"),
    );
    None
}

/// Runs headless Chromium on `url` with `extra` flags and a fresh profile; returns (stdout, stderr).
fn run_chromium(bin: &Path, profile: &Path, url: &str, extra: &[String]) -> (String, String) {
    let out_path = profile.with_extension("stdout");
    let err_path = profile.with_extension("stderr");
    let mut child = Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            // Any attempt to reach a host fails, and shows in the log.
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .expect("start chromium");
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(
                status.success(),
                "chromium failed ({status}): {}",
                std::fs::read_to_string(&err_path).unwrap()
            );
            break;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 120 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    (std::fs::read_to_string(&out_path).unwrap(), std::fs::read_to_string(&err_path).unwrap())
}

/// The value of `attr="..."` on the element with `id="twip-check"` in a DOM dump.
fn marker(dom: &str, attr: &str) -> Option<String> {
    let start = dom.find("id=\"twip-check\"")?;
    let tag_start = dom[..start].rfind('<')?;
    let tag = &dom[tag_start..tag_start + dom[tag_start..].find('>')?];
    let key = format!("{attr}=\"");
    let i = tag.find(&key)? + key.len();
    Some(tag[i..i + tag[i..].find('"')?].to_string())
}

#[test]
fn report_loads_in_headless_chromium() {
    let Some(bin) = chromium() else { return };
    let dir = scratch("browser");
    let sc = root().join("scenarios/fig4.toml");
    let o = twip(&dir, &["simulate", sc.to_str().unwrap(), "--out", "res", "--set", "simulation.duration=2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = twip(&dir, &["animate", "res", "--fps", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = twip(&dir, &["report", "res"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = dir.join("res/report.html").canonicalize().unwrap();
    let url = format!("file://{}", report.display());

    // 1. The DOM after load: the page's own check of its images, and no outside references.
    let netlog = dir.join("netlog.json");
    let (dom, log) = run_chromium(
        &bin,
        &dir.join("profile-dom"),
        &url,
        &["--dump-dom".into(), format!("--log-net-log={}", netlog.display())],
    );
    assert!(dom.contains("<h2>Metrics</h2>"), "the DOM dump lacks the report: {dom:.400}");
    let images =
        marker(&dom, "data-images").unwrap_or_else(|| panic!("no check marker in the DOM; log:\n{log}"));
    let loaded = marker(&dom, "data-loaded").unwrap();
    assert_eq!(images, "3", "response, internals, animation");
    assert_eq!(loaded, images, "only {loaded} of {images} images decoded");
    assert_eq!(marker(&dom, "data-errors").as_deref(), Some("0"), "script errors on the page");
    for attr in ["src=\"http", "href=\"http", "src=\"//", "href=\"//"] {
        assert!(!dom.contains(attr), "the page refers to the network: {attr}");
    }
    // Console messages (errors, CSP violations) and failed requests show in Chromium's log.
    for line in log.lines() {
        assert!(!line.contains(":CONSOLE"), "console message: {line}");
        assert!(!line.contains("net::ERR_"), "network request: {line}");
        assert!(!line.contains("Refused to"), "blocked request: {line}");
    }

    // Chromium's network log: no request made on behalf of the page (requests the browser makes
    // for itself, such as update checks, belong to no file:// page and are left aside).
    let events = read_json(&netlog);
    let page_requests: Vec<String> = events["events"]
        .as_array()
        .expect("a net log with events")
        .iter()
        .filter_map(|e| {
            let p = e.get("params")?;
            let url = p.get("url")?.as_str()?;
            let key = p.get("network_isolation_key").and_then(|k| k.as_str()).unwrap_or("");
            (key.contains("file://") && !url.starts_with("file:") && !url.starts_with("data:"))
                .then(|| url.to_string())
        })
        .collect();
    assert!(page_requests.is_empty(), "the page made network requests: {page_requests:?}");

    // 2. A screenshot: a PNG of the window size, not blank, with the figures' colours in it.
    let shot = dir.join("shot.png");
    let (_, log) = run_chromium(
        &bin,
        &dir.join("profile-shot"),
        &url,
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1200,3000".into(),
            "--hide-scrollbars".into(),
        ],
    );
    assert!(shot.exists(), "no screenshot written; log:\n{log}");
    let (w, h, rgb) = decode_png(&shot);
    assert_eq!((w, h), (1200, 3000));
    let share = ink(&rgb);
    assert!(share > 0.05, "the screenshot is nearly blank ({share:.4} inked)");
    let coloured = rgb.chunks_exact(3).filter(|p| saturated(p)).count();
    assert!(coloured > 5000, "no figure visible in the screenshot ({coloured} coloured pixels)");
    std::fs::remove_dir_all(&dir).ok();
}
