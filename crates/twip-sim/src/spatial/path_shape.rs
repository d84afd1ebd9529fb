//! Placeholder while the core's path follower lands.
use twip_core::Setpoint;
use twip_core::control::heading::HeadingSetpoint;
use twip_core::spatial::SpatialState;

/// Placeholder.
#[derive(Clone, Debug, PartialEq)]
pub struct PathScenario;
/// Placeholder.
#[derive(Clone, Debug, PartialEq)]
pub struct PathShape;
impl PathScenario {
    pub(crate) fn follower(&self) -> PathFollowerStub<'_> {
        PathFollowerStub(self)
    }
}
#[allow(dead_code)]
pub(crate) struct PathFollowerStub<'a>(&'a PathScenario);
pub(crate) struct Out {
    pub setpoint: Setpoint<f64>,
    pub heading: HeadingSetpoint<f64>,
    pub reference: R,
    pub cross_track: f64,
    pub heading_error: f64,
}
pub(crate) struct R {
    pub pos: [f64; 2],
}
pub(crate) struct L;
impl L {
    pub fn length(&self) -> f64 {
        0.0
    }
}
impl PathFollowerStub<'_> {
    pub fn step(&mut self, _: f64, _: &SpatialState<f64>) -> Out {
        Out {
            setpoint: Setpoint::default(),
            heading: HeadingSetpoint::default(),
            reference: R { pos: [0.0; 2] },
            cross_track: 0.0,
            heading_error: 0.0,
        }
    }
    pub fn path(&self) -> L {
        L
    }
}
