//! The spatial robot: two wheels, two motor torques, heading `psi` and a plane position
//! (docs/TURNING.md).
//!
//! State `[X, Y, psi, x, theta, x_dot, theta_dot, psi_dot]` ([`SpatialState`]): the axle midpoint
//! `(X, Y)` in the world plane, the heading `psi` (counter-clockwise from `X`), the arc length `x`
//! along the wheels' path, the pitch `theta` (as in the planar model), and the rates. Generalized
//! speeds `(x_dot, theta_dot, psi_dot)`; the plane position follows from the nonholonomic
//! constraint `X_dot = x_dot cos psi`, `Y_dot = x_dot sin psi`.
//!
//! With `J(theta) = a + k sin²(theta)` the yaw inertia ([`YawPi`]) and `s, c = sin, cos theta`:
//! ```text
//! | pi1     pi2 c   0 | | x_ddot     |   | tau / r + pi2 s (theta_dot² + psi_dot²)                 |
//! | pi2 c   pi3     0 | | theta_ddot | = | -tau    + pi4 s + k s c psi_dot²                        |
//! | 0       0       J | | psi_ddot   |   | d / (2 r) (tau_r - tau_l) - (2 k s c theta_dot + pi2 s x_dot) psi_dot |
//! ```
//! with `tau = tau_l + tau_r`. The `pi2 s psi_dot²` of the first row and the `pi2 s x_dot psi_dot`
//! of the third are the two terms the rolling constraints create (Lagrange's equations of the
//! reduced kinetic energy lose them; they do no work). With `psi_dot = 0` and equal torques the
//! first two rows are the planar model's, operation for operation ([`SpatialModel::accelerations`]
//! calls the planar kernel).

mod model;
mod params;
mod state;

pub use model::{SpatialLinearization, SpatialModel, linearize_spatial};
pub use params::{SPATIAL_PARAM_NAMES, SpatialParams, YawPi};
pub use state::SpatialState;
