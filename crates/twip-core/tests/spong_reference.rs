//! Spong's robust law against an independent 50-digit evaluation (mpmath) on 200 random cases,
//! 100 in each branch of eq 2.8. Expected values: `tests/data/spong_mpmath.csv`, made by
//! `tools/reference/spong_mpmath.py` from docs/CONVENTIONS.md (no twip code). Bound: 1e-12 relative
//! (vector norm of the error over the norm of the force).

use twip_core::control::spong::{RobustGains, spong_law};
use twip_core::{Pi, Setpoint, State};

#[test]
fn spong_law_matches_mpmath_in_both_branches() {
    let data = include_str!("data/spong_mpmath.csv");
    let mut worst = 0.0f64;
    let mut branches = [0usize; 2];
    for line in data.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        let s = State::new(v[0], v[1], v[2], v[3]);
        let sp = Setpoint { x: v[4], x_dot: v[5], x_ddot: v[6] };
        let gains = RobustGains { lambda: [v[7], v[8]], k: [v[9], v[10]], rho: v[11], eps: v[12] };
        let pi = Pi([v[13], v[14], v[15], v[16]]);
        let branch = v[17] as usize;
        let t = spong_law(&gains, &pi, gains.rho, &s, &sp);
        assert_eq!(usize::from(t.w_norm > gains.eps), branch, "branch mismatch at {line}");
        branches[branch] += 1;
        let (fx, ft) = (v[18], v[19]);
        let err = ((t.tau_vec[0] - fx).powi(2) + (t.tau_vec[1] - ft).powi(2)).sqrt();
        let rel = err / (fx * fx + ft * ft).sqrt();
        worst = worst.max(rel);
    }
    assert_eq!(branches, [100, 100]);
    assert!(worst <= 1e-12, "worst relative error {worst:e}");
    eprintln!("Spong law vs mpmath: worst relative error {worst:.3e} over 200 cases");
}
