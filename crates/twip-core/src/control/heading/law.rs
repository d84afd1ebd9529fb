//! One type for any heading law ([`HeadingLaw`]) and the names scenario files use for them
//! ([`HeadingKind`], one table: [`HEADING_KINDS`]).

use super::{
    HeadingController, HeadingLqr, HeadingLqrConfig, HeadingPd, HeadingPdConfig, HeadingRobust,
    HeadingRobustConfig, HeadingSetpoint,
};
use crate::spatial::{SpatialParams, SpatialState};
use crate::{ParamError, Real, Telemetry};

/// Which heading law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HeadingKind {
    /// [`HeadingPd`]: computed torque with a PD.
    #[default]
    Pd,
    /// [`HeadingLqr`]: LQR on the yaw block at rest, inertia feedforward.
    Lqr,
    /// [`HeadingRobust`]: Spong's robust law with the adaptive bound.
    AdaptiveRobust,
}

/// A row of [`HEADING_KINDS`]: a kind, its name in scenario files and a one-line summary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HeadingKindInfo {
    /// The kind.
    pub kind: HeadingKind,
    /// Its name in scenario files.
    pub name: &'static str,
    /// What it is, in one line.
    pub summary: &'static str,
}

/// Every heading law with its scenario name and summary (the one place they are written).
pub const HEADING_KINDS: [HeadingKindInfo; 3] = [
    HeadingKindInfo {
        kind: HeadingKind::Pd,
        name: "pd",
        summary: "computed torque on the belief's yaw row with a PD on the heading error",
    },
    HeadingKindInfo {
        kind: HeadingKind::Lqr,
        name: "lqr",
        summary: "LQR on the yaw block of the linearization at rest, with an inertia feedforward",
    },
    HeadingKindInfo {
        kind: HeadingKind::AdaptiveRobust,
        name: "adaptive_robust",
        summary: "Spong's robust law with the adaptive bound on the yaw row (the paper's law)",
    },
];

impl HeadingKind {
    /// This kind's row of [`HEADING_KINDS`].
    #[must_use]
    pub fn info(self) -> HeadingKindInfo {
        let fallback = HeadingKindInfo { kind: self, name: "", summary: "" };
        HEADING_KINDS.iter().find(|k| k.kind == self).copied().unwrap_or(fallback)
    }

    /// The name in scenario files (`"pd"`, `"lqr"`, `"adaptive_robust"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// A one-line summary.
    #[must_use]
    pub fn summary(self) -> &'static str {
        self.info().summary
    }

    /// The kind named `name`, if any.
    ///
    /// ```
    /// use twip_core::control::heading::HeadingKind;
    /// assert_eq!(HeadingKind::from_name("adaptive_robust"), Some(HeadingKind::AdaptiveRobust));
    /// assert_eq!(HeadingKind::Lqr.name(), "lqr");
    /// assert_eq!(HeadingKind::from_name("pid"), None);
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        HEADING_KINDS.iter().find(|k| k.name == name).map(|k| k.kind)
    }
}

/// Any of the heading laws, as one `Copy` value (for scenario files and firmware that choose the
/// law at load time).
///
/// ```
/// use twip_core::control::heading::{HeadingController, HeadingKind, HeadingLaw, HeadingSetpoint};
/// use twip_core::spatial::{SpatialParams, SpatialState};
/// use twip_core::Telemetry;
///
/// let mut law = HeadingLaw::<f64>::paper(HeadingKind::AdaptiveRobust, SpatialParams::paper())?;
/// let sp = HeadingSetpoint { psi: -0.2, ..HeadingSetpoint::default() };
/// assert!(law.control(1e-3, &SpatialState::default(), &sp) < 0.0);
/// assert_eq!(law.signal_names()[3], "rho_hat_psi");
/// # Ok::<(), twip_core::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeadingLaw<T> {
    /// [`HeadingPd`].
    Pd(HeadingPd<T>),
    /// [`HeadingLqr`].
    Lqr(HeadingLqr<T>),
    /// [`HeadingRobust`].
    AdaptiveRobust(HeadingRobust<T>),
}

impl<T: Real> HeadingLaw<T> {
    /// The law of `kind` with its `paper()` settings and the given belief.
    ///
    /// # Errors
    /// An invalid belief (the field it names).
    pub fn paper(kind: HeadingKind, belief: SpatialParams<T>) -> Result<Self, ParamError> {
        Ok(match kind {
            HeadingKind::Pd => {
                Self::Pd(HeadingPd::try_new(HeadingPdConfig { belief, ..HeadingPdConfig::paper() })?)
            }
            HeadingKind::Lqr => {
                Self::Lqr(HeadingLqr::try_new(HeadingLqrConfig { belief, ..HeadingLqrConfig::paper() })?)
            }
            HeadingKind::AdaptiveRobust => {
                Self::AdaptiveRobust(HeadingRobust::try_new(HeadingRobustConfig {
                    belief,
                    ..HeadingRobustConfig::paper()
                })?)
            }
        })
    }

    /// Which law this is.
    #[must_use]
    pub const fn kind(&self) -> HeadingKind {
        match self {
            Self::Pd(_) => HeadingKind::Pd,
            Self::Lqr(_) => HeadingKind::Lqr,
            Self::AdaptiveRobust(_) => HeadingKind::AdaptiveRobust,
        }
    }
}

impl<T: Real> From<HeadingPd<T>> for HeadingLaw<T> {
    fn from(c: HeadingPd<T>) -> Self {
        Self::Pd(c)
    }
}

impl<T: Real> From<HeadingLqr<T>> for HeadingLaw<T> {
    fn from(c: HeadingLqr<T>) -> Self {
        Self::Lqr(c)
    }
}

impl<T: Real> From<HeadingRobust<T>> for HeadingLaw<T> {
    fn from(c: HeadingRobust<T>) -> Self {
        Self::AdaptiveRobust(c)
    }
}

impl<T: Real> HeadingController<T> for HeadingLaw<T> {
    #[inline]
    fn control(&mut self, dt: T, state: &SpatialState<T>, setpoint: &HeadingSetpoint<T>) -> T {
        match self {
            Self::Pd(c) => c.control(dt, state, setpoint),
            Self::Lqr(c) => c.control(dt, state, setpoint),
            Self::AdaptiveRobust(c) => c.control(dt, state, setpoint),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Pd(c) => c.reset(),
            Self::Lqr(c) => c.reset(),
            Self::AdaptiveRobust(c) => c.reset(),
        }
    }
}

impl<T: Real> Telemetry<T> for HeadingLaw<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        match self {
            Self::Pd(c) => c.signal_names(),
            Self::Lqr(c) => c.signal_names(),
            Self::AdaptiveRobust(c) => c.signal_names(),
        }
    }

    fn signals(&self, out: &mut [T]) {
        match self {
            Self::Pd(c) => c.signals(out),
            Self::Lqr(c) => c.signals(out),
            Self::AdaptiveRobust(c) => c.signals(out),
        }
    }
}
