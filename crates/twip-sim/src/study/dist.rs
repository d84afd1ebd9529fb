//! `--vary KEY=DIST`: which scenario key a sweep varies and how its value is drawn.
//!
//! | DIST | run `i` gets |
//! | --- | --- |
//! | `uniform(a,b)` | `a + (b - a)·u`, `u` uniform in `[0, 1)` (53 random bits), `a < b` |
//! | `normal(mu,sigma)` | a normal draw (`rand_distr::Normal`), `sigma > 0`; no truncation |
//! | `pct(p)` | uniform within `±p %` of the scenario's own value `v`: `uniform(v(1 - p/100), v(1 + p/100))` |
//! | `list(v1,v2,..)` | element `i mod len` (no randomness); elements are passed as written, like `--set` values |
//!
//! The "scenario's own value" of `pct` is, in this order: the last base `--set` of that key, the
//! value in the file, or the default the scenario validated to (see [`scenario_value`]).

use super::ArgError;
use crate::scenario::Scenario;
use crate::scenario::overrides::parse_override;
use rand::Rng;
use rand_distr::{Distribution, Normal};
use std::fmt;
use std::str::FromStr;
use twip_core::spatial::{SPATIAL_PARAM_NAMES, SpatialParams};

/// A distribution of `--vary KEY=DIST`.
#[derive(Debug, Clone, PartialEq)]
pub enum Dist {
    /// `uniform(a,b)`.
    Uniform {
        /// Lower end `a`.
        low: f64,
        /// Upper end `b` (excluded).
        high: f64,
    },
    /// `normal(mu,sigma)`.
    Normal {
        /// Mean `mu`.
        mean: f64,
        /// Standard deviation `sigma > 0`.
        std_dev: f64,
    },
    /// `pct(p)`: uniform within `±p %` of the scenario's own value.
    Pct(f64),
    /// `list(v1,v2,..)`: run `i` takes element `i mod len`.
    List(Vec<String>),
}

/// One `--vary KEY=DIST` argument.
#[derive(Debug, Clone, PartialEq)]
pub struct VarySpec {
    /// Dotted scenario key, e.g. `plant.body_mass`.
    pub key: String,
    /// How its value is drawn.
    pub dist: Dist,
    /// The argument as given (for provenance and error messages).
    pub arg: String,
}

impl fmt::Display for VarySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.arg)
    }
}

fn number(arg: &str, what: &str, s: &str) -> Result<f64, ArgError> {
    let v: f64 = s.trim().parse().map_err(|_| ArgError::Vary {
        arg: arg.to_string(),
        reason: format!("{what} `{}` is not a number", s.trim()),
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ArgError::Vary { arg: arg.to_string(), reason: format!("{what} must be finite (got {v})") })
    }
}

impl FromStr for VarySpec {
    type Err = ArgError;

    fn from_str(s: &str) -> Result<Self, ArgError> {
        let bad = |reason: String| ArgError::Vary { arg: s.to_string(), reason };
        let (key, dist) = s.split_once('=').ok_or_else(|| bad("no `=`".into()))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|p| p.trim().is_empty() || p.contains(char::is_whitespace)) {
            return Err(bad("the key must be a dotted path such as `plant.body_mass`".into()));
        }
        let dist = dist.trim();
        let (name, rest) =
            dist.split_once('(').ok_or_else(|| bad(format!("`{dist}` is not a distribution (no `(`)")))?;
        let args = rest.strip_suffix(')').ok_or_else(|| bad(format!("`{dist}` lacks its closing `)`")))?;
        let args: Vec<&str> = args.split(',').map(str::trim).collect();
        let name = name.trim();
        let count = |n: usize| {
            if args.len() == n && args.iter().all(|a| !a.is_empty()) {
                Ok(())
            } else {
                Err(bad(format!("{name}(..) takes {n} number{}", if n == 1 { "" } else { "s" })))
            }
        };
        let dist = match name {
            "uniform" => {
                count(2)?;
                let (low, high) = (number(s, "a", args[0])?, number(s, "b", args[1])?);
                if !(low < high) {
                    return Err(bad(format!("uniform(a,b) needs a < b (got a = {low}, b = {high})")));
                }
                Dist::Uniform { low, high }
            }
            "normal" => {
                count(2)?;
                let (mean, std_dev) = (number(s, "mu", args[0])?, number(s, "sigma", args[1])?);
                if !(std_dev > 0.0) {
                    return Err(bad(format!("normal(mu,sigma) needs sigma > 0 (got {std_dev})")));
                }
                Dist::Normal { mean, std_dev }
            }
            "pct" => {
                count(1)?;
                let p = number(s, "p", args[0])?;
                if !(p > 0.0) {
                    return Err(bad(format!("pct(p) needs p > 0 (got {p})")));
                }
                Dist::Pct(p)
            }
            "list" => {
                if args.iter().any(|a| a.is_empty()) {
                    return Err(
                        bad("list(..) needs one or more non-empty values separated by commas".into()),
                    );
                }
                Dist::List(args.iter().map(|a| (*a).to_string()).collect())
            }
            other => return Err(bad(format!("unknown distribution `{other}`"))),
        };
        Ok(Self { key: key.to_string(), dist, arg: s.to_string() })
    }
}

/// A distribution ready to draw from (`pct` resolved against the scenario's value).
#[derive(Debug, Clone)]
pub(crate) enum Sampler {
    Uniform {
        low: f64,
        high: f64,
    },
    Normal(Normal<f64>),
    /// The elements as written and as TOML values (parsed once, as `--set` parses a value).
    List(Vec<(String, toml::Value)>),
}

impl Sampler {
    /// Resolves `dist`; `own` is the scenario's value of the key (needed by `pct` only).
    pub(crate) fn new(spec: &VarySpec, own: Option<f64>) -> Result<Self, String> {
        Ok(match &spec.dist {
            Dist::Uniform { low, high } => Self::Uniform { low: *low, high: *high },
            Dist::Normal { mean, std_dev } => Self::Normal(
                Normal::new(*mean, *std_dev).map_err(|e| format!("normal({mean},{std_dev}): {e}"))?,
            ),
            Dist::Pct(p) => {
                let v = own.ok_or_else(|| {
                    format!(
                        "pct(p) needs the scenario's own value of `{}`, but neither the scenario nor its \
                         defaults have one (is the key spelled right?)",
                        spec.key
                    )
                })?;
                if v == 0.0 {
                    return Err(format!(
                        "the scenario's value of `{}` is 0, so ±{p} % varies nothing; use uniform(a,b)",
                        spec.key
                    ));
                }
                let (a, b) = (v * (1.0 - p / 100.0), v * (1.0 + p / 100.0));
                Self::Uniform { low: a.min(b), high: a.max(b) }
            }
            Dist::List(items) => Self::List(
                items
                    .iter()
                    .map(|item| {
                        let value = crate::scenario::Edit::parse(&format!("v={item}"))
                            .map(|e| e.value)
                            .unwrap_or_else(|_| toml::Value::String(item.clone()));
                        (item.clone(), value)
                    })
                    .collect(),
            ),
        })
    }

    /// The value for run `i`, formatted for `--set` (exact for numbers).
    #[cfg(test)]
    pub(crate) fn draw<R: Rng + ?Sized>(&self, rng: &mut R, i: u64) -> String {
        self.draw_typed(rng, i).0
    }

    /// The value for run `i` as text (exact for numbers, as `--set` takes it) and as the TOML
    /// value that text stands for.
    pub(crate) fn draw_typed<R: Rng + ?Sized>(&self, rng: &mut R, i: u64) -> (String, toml::Value) {
        let number = |v: f64| (super::exact(v), toml::Value::Float(v));
        match self {
            Self::Uniform { low, high } => {
                // 53 random bits: u is uniform on the grid k·2^-53 in [0, 1).
                let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                number(low + (high - low) * u)
            }
            Self::Normal(n) => number(n.sample(rng)),
            Self::List(items) => items[(i % items.len() as u64) as usize].clone(),
        }
    }

    /// A value to check the key against the scenario with before the sweep starts: the
    /// scenario's own value when known, else the middle of the range or the mean, else every
    /// element of a list.
    pub(crate) fn probes(&self, own: Option<f64>) -> Vec<String> {
        match (self, own) {
            (Self::List(items), _) => items.iter().map(|(text, _)| text.clone()).collect(),
            (_, Some(v)) => vec![super::exact(v)],
            (Self::Uniform { low, high }, None) => vec![super::exact(0.5 * (low + high))],
            (Self::Normal(n), None) => vec![super::exact(n.mean())],
        }
    }
}

/// The scenario's own numeric value of `key`: the last base override of that key, else the value
/// in the scenario's file, else the default the scenario validated to. Keys with a validated
/// default: `plant.*` (the true parameters, with the spatial model's four of a spatial
/// scenario), `initial.*` (and the pose `X`, `Y`, `psi`, `psi_dot` of a spatial one), `simulation.{duration,dt,
/// control_period,fall_angle}`, `reference.{target,duration}`, `seed`, and below `controller.`
/// the belief's spatial keys (`nominal.track_width`, ..., of a spatial scenario) and whatever the
/// kind reports ([`ControllerConfig::value`](crate::kinds::ControllerConfig::value): its documented numeric keys, e.g.
/// `nominal.*`, the cascade's `lambda`, `k`, `time_scale`, ..., `fuzzy.*_scale`, `adapt.*`).
///
/// `Ok(None)`: no value known. `Err`: the key holds something that is not a number.
pub fn scenario_value(sc: &Scenario, key: &str) -> Result<Option<f64>, String> {
    let from_set = sc.overrides.iter().rev().find_map(|o| {
        let (path, value) = parse_override(o).ok()?;
        (path.join(".") == key).then_some(value)
    });
    if let Some(v) = from_set.or_else(|| sc.file_value(key).cloned()) {
        return match v {
            toml::Value::Float(f) => Ok(Some(f)),
            toml::Value::Integer(i) => Ok(Some(i as f64)),
            other => Err(format!("`{key}` is not a number in the scenario (it is `{other}`)")),
        };
    }
    Ok(validated_value(sc, key))
}

/// The spatial parameter `name` (one of [`SPATIAL_PARAM_NAMES`]) of `p`.
fn spatial_param(p: &SpatialParams<f64>, name: &str) -> Option<f64> {
    SPATIAL_PARAM_NAMES.iter().position(|n| *n == name).map(|j| p.spatial_array()[j])
}

fn validated_value(sc: &Scenario, key: &str) -> Option<f64> {
    let (section, rest) = key.split_once('.').unwrap_or((key, ""));
    let spatial = sc.spatial.as_ref();
    match section {
        "seed" if rest.is_empty() => Some(sc.seed as f64),
        "plant" => sc.params.get(rest).or_else(|| spatial_param(&spatial?.params, rest)),
        "initial" => {
            let s = &sc.initial;
            match rest {
                "x" => Some(s.x),
                "theta" => Some(s.theta),
                "x_dot" => Some(s.x_dot),
                "theta_dot" => Some(s.theta_dot),
                "X" => Some(spatial?.initial.px),
                "Y" => Some(spatial?.initial.py),
                "psi" => Some(spatial?.initial.psi),
                "psi_dot" => Some(spatial?.initial.psi_dot),
                _ => None,
            }
        }
        "simulation" => {
            let s = &sc.sim;
            match rest {
                "duration" => Some(s.duration),
                "dt" => Some(s.dt),
                "control_period" => Some(s.control_period),
                "fall_angle" => Some(s.fall_angle),
                _ => None,
            }
        }
        "reference" => match rest {
            "target" => Some(sc.reference.target),
            "duration" => Some(sc.reference.duration),
            _ => None,
        },
        "controller" => match rest.strip_prefix("nominal.") {
            // The belief's spatial keys are the spatial model's (the planar controller has none).
            Some(name) if SPATIAL_PARAM_NAMES.contains(&name) => spatial_param(&spatial?.belief, name),
            _ => sc.controller.value(rest),
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use twip_core::Params;

    fn parse(s: &str) -> Result<VarySpec, ArgError> {
        s.parse()
    }

    #[test]
    fn distributions_parse() {
        assert_eq!(
            parse("plant.body_mass=uniform(0.5, 0.9)").unwrap().dist,
            Dist::Uniform { low: 0.5, high: 0.9 }
        );
        assert_eq!(
            parse("initial.theta=normal(0,0.01)").unwrap().dist,
            Dist::Normal { mean: 0.0, std_dev: 0.01 }
        );
        let p = parse(" plant.com_distance = pct(30) ").unwrap();
        assert_eq!((p.key.as_str(), p.dist), ("plant.com_distance", Dist::Pct(30.0)));
        assert_eq!(
            parse("controller.fuzzy.defuzz=list(centroid, \"mom\")").unwrap().dist,
            Dist::List(vec!["centroid".into(), "\"mom\"".into()])
        );
        assert_eq!(parse("initial.theta=list(0.1)").unwrap().dist, Dist::List(vec!["0.1".into()]));
    }

    #[test]
    fn malformed_distributions_name_the_argument() {
        for (arg, words) in [
            ("plant.body_mass", "no `=`"),
            ("=pct(3)", "dotted path"),
            ("plant..x=pct(3)", "dotted path"),
            ("plant.body_mass=pct", "not a distribution"),
            ("plant.body_mass=pct(3", "closing"),
            ("plant.body_mass=pct()", "takes 1 number"),
            ("plant.body_mass=pct(-3)", "p > 0"),
            ("plant.body_mass=pct(x)", "`x` is not a number"),
            ("plant.body_mass=uniform(1)", "takes 2 numbers"),
            ("plant.body_mass=uniform(2,1)", "a < b"),
            ("plant.body_mass=uniform(1,inf)", "finite"),
            ("plant.body_mass=normal(1,0)", "sigma > 0"),
            ("plant.body_mass=normal(nan,1)", "finite"),
            ("plant.body_mass=list(1,,2)", "non-empty"),
            ("plant.body_mass=gauss(1,2)", "unknown distribution `gauss`"),
        ] {
            let e = parse(arg).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--vary `{arg}`")), "{e}");
            assert!(e.contains(words), "{arg}: {e}");
            assert!(e.contains("uniform(a,b), normal(mu,sigma), pct(p), list(v1,v2,..)"), "{e}");
        }
    }

    #[test]
    fn draws_are_in_range_and_exact() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let u = Sampler::new(&parse("k.a=uniform(-1,3)").unwrap(), None).unwrap();
        let p = Sampler::new(&parse("k.a=pct(30)").unwrap(), Some(2.0)).unwrap();
        for i in 0..1000 {
            let v: f64 = u.draw(&mut rng, i).parse().unwrap();
            assert!((-1.0..3.0).contains(&v));
            let v: f64 = p.draw(&mut rng, i).parse().unwrap();
            assert!((1.4..=2.6).contains(&v), "{v}");
        }
        let l = Sampler::new(&parse("k.a=list(a,b,c)").unwrap(), None).unwrap();
        assert_eq!((0..5).map(|i| l.draw(&mut rng, i)).collect::<Vec<_>>(), ["a", "b", "c", "a", "b"]);
        assert!(Sampler::new(&parse("k.a=pct(30)").unwrap(), None).is_err());
        assert!(Sampler::new(&parse("k.a=pct(30)").unwrap(), Some(0.0)).unwrap_err().contains("is 0"));
    }

    #[test]
    fn normal_draws_have_the_asked_moments() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let n = Sampler::new(&parse("k.a=normal(2,0.5)").unwrap(), None).unwrap();
        let xs: Vec<f64> = (0..20_000).map(|i| n.draw(&mut rng, i).parse().unwrap()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
        // Standard errors: 0.5/sqrt(20000) = 0.0035 for the mean, ~0.0025 for the variance.
        assert!((mean - 2.0).abs() < 0.015, "{mean}");
        assert!((var - 0.25).abs() < 0.012, "{var}");
    }

    #[test]
    fn own_values_come_from_set_then_file_then_defaults() {
        let text = "[plant]\nbody_mass = 0.7\n[initial]\ntheta = 1\n[controller]\nkind = \"fuzzy\"\n";
        let sc = Scenario::from_toml_str(text, "t.toml", &["plant.com_distance=0.2".into()]).unwrap();
        assert_eq!(scenario_value(&sc, "plant.body_mass"), Ok(Some(0.7)));
        assert_eq!(scenario_value(&sc, "plant.com_distance"), Ok(Some(0.2)));
        assert_eq!(scenario_value(&sc, "initial.theta"), Ok(Some(1.0)));
        let paper = Params::<f64>::paper();
        assert_eq!(scenario_value(&sc, "plant.wheel_mass"), Ok(Some(paper.wheel_mass)));
        assert_eq!(scenario_value(&sc, "controller.nominal.body_inertia"), Ok(Some(paper.body_inertia)));
        assert_eq!(scenario_value(&sc, "controller.fuzzy.u_scale"), Ok(Some(1.0)));
        assert_eq!(scenario_value(&sc, "simulation.duration"), Ok(Some(20.0)));
        assert_eq!(scenario_value(&sc, "plant.body_mas"), Ok(None));
        assert!(scenario_value(&sc, "controller.kind").unwrap_err().contains("not a number"));
        let sc = Scenario::from_toml_str("[controller.nominal]\nbody_mass = 0.9\n", "t.toml", &[]).unwrap();
        assert_eq!(scenario_value(&sc, "controller.nominal.body_mass"), Ok(Some(0.9)));
        assert_eq!(scenario_value(&sc, "controller.nominal.wheel_radius"), Ok(Some(paper.wheel_radius)));
        // The belief is not the paper's robot, so the default scaling derives the bound's cap
        // from it (rho_max = 1 kg times pi1 / 0.714 kg); with the paper's scaling it is 1.
        let pi1 = 0.076 + 0.9 + 3.42e-5 / (0.03 * 0.03);
        assert_eq!(scenario_value(&sc, "controller.adapt.rho_max"), Ok(Some(pi1 / 0.714)));
        let set = ["controller.scaling=paper".to_string()];
        let sc = Scenario::from_toml_str("[controller.nominal]\nbody_mass = 0.9\n", "t.toml", &set).unwrap();
        assert_eq!(scenario_value(&sc, "controller.adapt.rho_max"), Ok(Some(1.0)));
    }

    /// A spatial scenario's own values of its spatial keys: the true robot's and the belief's
    /// four parameters and the initial pose (so that `pct` varies them).
    #[test]
    fn own_values_of_the_spatial_keys() {
        let text = "[plant]\nmodel = \"spatial\"\ntrack_width = 0.2\n[initial]\npsi = 0.5\n\
                    [controller.nominal]\nfrom = \"paper\"\n";
        let sc = Scenario::from_toml_str(text, "t.toml", &[]).unwrap();
        let paper = SpatialParams::<f64>::paper();
        assert_eq!(scenario_value(&sc, "plant.track_width"), Ok(Some(0.2)));
        assert_eq!(scenario_value(&sc, "plant.body_yaw_inertia"), Ok(Some(paper.body_yaw_inertia)));
        assert_eq!(scenario_value(&sc, "controller.nominal.track_width"), Ok(Some(paper.track_width)));
        assert_eq!(
            scenario_value(&sc, "controller.nominal.wheel_diametral_inertia"),
            Ok(Some(paper.wheel_diametral_inertia))
        );
        assert_eq!(scenario_value(&sc, "controller.nominal.body_mass"), Ok(Some(paper.planar.body_mass)));
        assert_eq!(scenario_value(&sc, "initial.psi"), Ok(Some(0.5)));
        assert_eq!(scenario_value(&sc, "initial.psi_dot"), Ok(Some(0.0)));
        // A planar scenario has none of them.
        let planar = Scenario::from_toml_str("", "t.toml", &[]).unwrap();
        assert_eq!(scenario_value(&planar, "plant.track_width"), Ok(None));
        assert_eq!(scenario_value(&planar, "controller.nominal.track_width"), Ok(None));
        assert_eq!(scenario_value(&planar, "initial.psi"), Ok(None));
    }
}
