//! `twip sweep` draws histograms and a settling-time ECDF; `twip roa` draws an outcome map per
//! controller; `--no-plots` skips them.

use crate::common::*;

#[test]
fn sweep_and_roa_draw_their_figures() {
    let dir = scratch("studyplots");
    let sc = root().join("scenarios/fig4.toml");
    let sc = sc.to_str().unwrap();
    let o = twip(
        &dir,
        &[
            "sweep",
            sc,
            "--runs",
            "6",
            "--seed",
            "3",
            "--vary",
            "plant.body_mass=pct(10)",
            "--set",
            "simulation.duration=14",
            "--out",
            "mc",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["hist-settling_time", "hist-max_abs_theta", "hist-peak_abs_tau", "ecdf-settling_time"] {
        let (w, h, rgb) = decode_png(&dir.join(format!("mc/{f}.png")));
        assert!(w > 400 && h > 300, "{f}: {w}x{h}");
        assert!(ink(&rgb) > 0.02, "{f} is blank");
        assert!(dir.join(format!("mc/{f}.svg")).exists());
    }
    let o = twip(
        &dir,
        &[
            "roa",
            sc,
            "--theta0=-0.5:0.5:3",
            "--theta-dot0=-1:1:3",
            "--controllers",
            "adaptive_robust_fuzzy,fuzzy",
            "--set",
            "simulation.duration=3",
            "--set",
            "reference.kind=hold",
            "--out",
            "roa",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for c in ["adaptive_robust_fuzzy", "fuzzy"] {
        let (_, _, rgb) = decode_png(&dir.join(format!("roa/roa-{c}.png")));
        assert!(ink(&rgb) > 0.05, "roa-{c} is blank");
    }
    let o = twip(
        &dir,
        &[
            "sweep",
            sc,
            "--runs",
            "2",
            "--vary",
            "plant.body_mass=pct(10)",
            "--set",
            "simulation.duration=1",
            "--no-plots",
            "--out",
            "np",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("np/hist-settling_time.png").exists());
}
