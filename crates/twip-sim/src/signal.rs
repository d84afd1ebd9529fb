//! Open-loop torque signals: functions of time evaluated at every integrator stage.

/// A torque signal `tau(t)` [N·m].
#[derive(Clone, Debug, PartialEq)]
pub enum TorqueSignal {
    /// `tau(t) = value`.
    Constant {
        /// Torque [N·m].
        value: f64,
    },
    /// `tau(t) = amplitude * sin(omega t + phase)`.
    Sine {
        /// Amplitude [N·m].
        amplitude: f64,
        /// Angular frequency [rad/s].
        omega: f64,
        /// Phase \[rad\].
        phase: f64,
    },
    /// Piecewise-linear interpolation of samples `(t_i, tau_i)`, held constant outside their range.
    Table {
        /// Strictly increasing sample times \[s\].
        t: Vec<f64>,
        /// Torque samples [N·m].
        tau: Vec<f64>,
    },
    /// The sum of two signals (the two wheels' torques of a spatial open-loop run).
    Sum(Box<[TorqueSignal; 2]>),
}

impl TorqueSignal {
    /// The torque at time `t` \[s\].
    ///
    /// ```
    /// use twip_sim::signal::TorqueSignal;
    /// let s = TorqueSignal::Table { t: vec![0.0, 1.0], tau: vec![0.0, 2.0] };
    /// assert_eq!(s.at(0.25), 0.5);
    /// assert_eq!(s.at(5.0), 2.0);
    /// ```
    #[must_use]
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Self::Constant { value } => *value,
            Self::Sine { amplitude, omega, phase } => amplitude * (omega * t + phase).sin(),
            Self::Table { t: ts, tau } => interpolate(ts, tau, t),
            Self::Sum(pair) => pair[0].at(t) + pair[1].at(t),
        }
    }
}

fn interpolate(ts: &[f64], ys: &[f64], t: f64) -> f64 {
    let (Some(&t0), Some(&t1)) = (ts.first(), ts.last()) else {
        return 0.0;
    };
    if t <= t0 {
        return ys[0];
    }
    if t >= t1 {
        return ys[ys.len() - 1];
    }
    // First index with ts[i] > t; 1 <= i < len because t0 < t < t1.
    let i = ts.partition_point(|&x| x <= t);
    let (xa, xb, ya, yb) = (ts[i - 1], ts[i], ys[i - 1], ys[i]);
    ya + (yb - ya) * (t - xa) / (xb - xa)
}

/// Parses the two wheel torques from CSV text with columns `t,tau_left,tau_right` (a header line
/// is optional), as two tables on the same times; the same checks as [`parse_torque_csv`].
pub fn parse_wheel_torques_csv(text: &str) -> Result<[TorqueSignal; 2], String> {
    let (mut t, mut left, mut right) = (Vec::new(), Vec::new(), Vec::new());
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let [a, b, c] = cells.as_slice() else {
            return Err(format!("line {}: expected three columns `t,tau_left,tau_right`", n + 1));
        };
        let (Ok(ta), Ok(l), Ok(r)) = (a.parse::<f64>(), b.parse::<f64>(), c.parse::<f64>()) else {
            if t.is_empty() && n == 0 {
                continue; // header
            }
            return Err(format!("line {}: `{line}` is not three numbers", n + 1));
        };
        if !(ta.is_finite() && l.is_finite() && r.is_finite()) {
            return Err(format!("line {}: values must be finite", n + 1));
        }
        if t.last().is_some_and(|&last| ta <= last) {
            return Err(format!("line {}: times must be strictly increasing", n + 1));
        }
        t.push(ta);
        left.push(l);
        right.push(r);
    }
    if t.is_empty() {
        return Err("no data rows".into());
    }
    Ok([TorqueSignal::Table { t: t.clone(), tau: left }, TorqueSignal::Table { t, tau: right }])
}

/// Parses a torque table from CSV text with columns `t,tau` (a header line is optional).
///
/// Times must be finite and strictly increasing, torques finite; at least one row.
pub fn parse_torque_csv(text: &str) -> Result<TorqueSignal, String> {
    let mut t = Vec::new();
    let mut tau = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut cols = line.split(',').map(str::trim);
        let (Some(a), Some(b), None) = (cols.next(), cols.next(), cols.next()) else {
            return Err(format!("line {}: expected two columns `t,tau`", n + 1));
        };
        let (Ok(ta), Ok(tb)) = (a.parse::<f64>(), b.parse::<f64>()) else {
            if t.is_empty() && n == 0 {
                continue; // header
            }
            return Err(format!("line {}: `{line}` is not two numbers", n + 1));
        };
        if !ta.is_finite() || !tb.is_finite() {
            return Err(format!("line {}: values must be finite", n + 1));
        }
        if let Some(&last) = t.last()
            && ta <= last
        {
            return Err(format!("line {}: times must be strictly increasing", n + 1));
        }
        t.push(ta);
        tau.push(tb);
    }
    if t.is_empty() {
        return Err("no data rows".into());
    }
    Ok(TorqueSignal::Table { t, tau })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_parsing_and_errors() {
        let s = parse_torque_csv("t,tau\n0,0\n1,1\n2,0\n").unwrap();
        assert_eq!(s.at(1.5), 0.5);
        assert!(parse_torque_csv("t,tau\n").is_err());
        assert!(parse_torque_csv("0,0\n0,1\n").unwrap_err().contains("increasing"));
        assert!(parse_torque_csv("0,0\n1,x\n").unwrap_err().contains("line 2"));
        assert!(parse_torque_csv("0,0,0\n").is_err());
    }
}
