//! What a run's summary says, in words that apply to the kind of controller that ran it: an
//! open-loop run (a torque fixed in advance) has no balance to keep and no position target to
//! reach, so it is neither "balanced" nor "off by 9.8 m".

use twip_sim::kinds::Registry;
use twip_sim::metrics::Summary;

/// `true` unless `kind` is a registered kind that does not close the loop (`open_loop`); a kind
/// the built-in registry does not know (a custom one) is taken to close it.
#[must_use]
pub fn closes_loop(kind: &str) -> bool {
    Registry::builtin().entry(kind).is_none_or(|e| e.closed_loop)
}

/// The `outcome:` line of `twip simulate`.
#[must_use]
pub fn outcome_line(s: &Summary) -> String {
    match s.fall_time {
        Some(t) => format!("outcome:      FELL at t = {t:.3} s"),
        None if closes_loop(&s.controller) => format!("outcome:      balanced for {:.3} s", s.duration),
        None => format!(
            "outcome:      did not fall within {:.3} s (open loop: nothing balances it; max |theta| {:.4} rad)",
            s.duration, s.max_abs_theta
        ),
    }
}

/// The `settled:` line of `twip simulate` (a `position:` line for open loop: no target).
#[must_use]
pub fn position_line(s: &Summary) -> String {
    if !closes_loop(&s.controller) {
        return format!("position:     open loop, no position target (final x = {:.4} m)", s.final_state.x);
    }
    match s.settling_time {
        Some(t) => {
            format!("settled:      {t:.3} s (|x - {}| < 1 cm), overshoot {:.3} m", s.target, s.overshoot)
        }
        None => format!("settled:      no (final position error {:.3} m)", s.final_position_error),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use twip_sim::{Scenario, run_scenario};

    fn summary(kind: &str, theta: f64) -> Summary {
        let text = format!(
            "[initial]\ntheta = {theta}\n[simulation]\nduration = 0.5\n[controller]\nkind = \"{kind}\"\n"
        );
        let sc = Scenario::from_toml_str(&text, "test", &[]).unwrap();
        run_scenario(&sc, false).unwrap().summary
    }

    #[test]
    fn open_loop_is_neither_balanced_nor_off_target() {
        assert!(!closes_loop("open_loop"));
        assert!(Registry::builtin().closed_loop_kinds().iter().all(|k| closes_loop(k)));
        assert!(closes_loop("a_custom_kind"));

        // Zero torque from a small tilt: the robot tips over but has not fallen after 0.5 s.
        let s = summary("open_loop", 0.05);
        assert!(s.fall_time.is_none() && s.max_abs_theta > 0.1, "{s:?}");
        let (o, p) = (outcome_line(&s), position_line(&s));
        assert!(!o.contains("balanced") && o.contains("did not fall") && o.contains("open loop"), "{o}");
        assert!(!p.contains("error") && !p.contains("settled") && p.contains("no position target"), "{p}");

        let s = summary("lqr", 0.05);
        assert!(outcome_line(&s).contains("balanced for 0.500 s"));
        assert!(position_line(&s).starts_with("settled:      no (final position error"));
    }
}
