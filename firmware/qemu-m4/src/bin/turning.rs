//! twip's spatial robot on a Cortex-M4F: the paper's robot follows a figure-eight, the whole
//! closed loop in f32 on the target (QEMU `mps2-an386`) — the firmware twin of the host scenario
//! `scenarios/turn-figure-eight.toml`.
//!
//! - Controllers, each sampled every `DT` = 1 ms, with the settings that scenario resolves to:
//!   - the sum channel `τ_L + τ_R`: `AdaptiveRobustFuzzy<f32>` with `CascadeConfig::paper(20, 20)`
//!     (the scenario's defaults: `scaling = "auto"`, which is `paper` on the paper's robot) and
//!     belief `Params::paper()`;
//!   - the difference channel `Δτ = τ_R − τ_L`: `HeadingRobust<f32>` with
//!     `HeadingRobustConfig::for_belief(SpatialParams::paper())`;
//!   - both setpoints from `PathFollower<f32>` on `Path::FigureEight` (centre 0, radius 1 m,
//!     heading 0) with `FollowerConfig::paper()` (speed 0.5 m/s);
//!   - the torques `τ_L = (τ_sum − Δτ)/2`, `τ_R = (τ_sum + Δτ)/2`, as `twip-sim`'s spatial stepper
//!     composes them.
//! - Plant: `SpatialModel<f32>` with the same (true = nominal) parameters `SpatialParams::paper()`,
//!   integrated by the core's `rk4_step` with one step of `DT` per sample, the torques held in
//!   between, from rest at the origin, for `STEPS` samples (30 s, the scenario's duration: the
//!   12.6 m path takes about 26 s, then the robot stands at its end).
//!
//! Output over semihosting (QEMU's stdout), in this order:
//! 1. `t,X,Y,psi,x,theta,tau_left,tau_right,cross_track` and one CSV row every `PRINT_EVERY`
//!    samples (10 ms), including t = 0 and the last sample;
//! 2. `calibration,...` lines describing the instruction counter (as `src/main.rs` prints them);
//! 3. `instructions,<what>,<min>,<median>,<max>,<samples>`: instructions per call at every
//!    `MEASURE_EVERY`-th sample along the closed-loop trajectory, each on a copy of the state it
//!    changes: the follower's `follow`, the cascade's and the heading law's `control` (on the
//!    setpoints the follower gives at that sample), the whole controller step (`follow`, both
//!    `control` calls and the torque split: what a robot runs per sample), and the plant's RK4
//!    step (simulation only); then where the follower's instructions go: its projection onto
//!    the path and its speed profile (the seek to the reference's piece and the look-ahead), each
//!    as `follow` calls it at that sample, and three `libm` functions through `twip_core::Real`
//!    at that sample's values (`sin_cos` of the heading: what the path code called before
//!    `twip_core::path` reduced its angles in `f32`; `atan2` and `sqrt`, which it still calls);
//! 4. `stack_bytes,<what>,<bytes>`: peak stack of one call of each part and of the step;
//! 5. `state_bytes,<what>,<bytes>`: the size of each value (settings and state) and of the three;
//! 6. `done,<samples>,<final X>,<final Y>,<final x>`.
//!
//! Exit code 0 on success; non-zero on a fall, a non-finite value, a rejected setting or a
//! failed calibration (the reason is printed as `error: ...`).
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::{ExceptionFrame, entry, exception};
use cortex_m_semihosting::{debug, hprintln};
use panic_semihosting as _;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::control::heading::{HeadingController, HeadingRobust, HeadingRobustConfig, HeadingSetpoint};
use twip_core::integrate::rk4_step;
use twip_core::path::{FollowerConfig, Path, PathFollower};
use twip_core::real::clamp;
use twip_core::spatial::{SpatialModel, SpatialParams, SpatialState};
use twip_core::{Controller, Params, Real, Setpoint, State};
use twip_firmware_qemu_m4::icount::{self, Counter};
use twip_firmware_qemu_m4::{Failure, exit};

/// Control period and integrator step [s].
const DT: f32 = 1e-3;
/// Samples after the initial one: 30 s of simulated time (the scenario's duration).
const STEPS: u32 = 30_000;
/// A CSV row every 10 samples (10 ms).
const PRINT_EVERY: u32 = 10;
/// Instruction counts at every 30th sample: 1000 samples spread over the whole run.
const MEASURE_EVERY: u32 = 30;
const SAMPLES: usize = (STEPS / MEASURE_EVERY) as usize;
/// The run counts as a fall past this tilt [rad] (the simulator's default `fall_angle`).
const FALL_ANGLE: f32 = core::f32::consts::FRAC_PI_2;
/// The sample whose calls are measured for stack use (on the second lobe, turning clockwise).
const STACK_SAMPLE: u32 = 18_000;
/// The figure-eight: each lobe's radius [m], the crossing (where it starts) and its heading there.
const RADIUS: f32 = 1.0;
const CENTER: [f32; 2] = [0.0, 0.0];
const HEADING: f32 = 0.0;
/// The follower's top speed along the path [m/s] (the scenario's `[path] speed`).
const SPEED: f32 = 0.5;

/// Per-call instruction counts, one per measured sample.
type Samples = twip_firmware_qemu_m4::Samples<SAMPLES>;

/// The controller of the spatial robot: the path follower gives both channels' setpoints, the
/// cascade drives the sum of the wheel torques, the heading law their difference.
#[derive(Clone, Copy)]
struct Controllers {
    follower: PathFollower<'static, f32>,
    cascade: AdaptiveRobustFuzzy<f32>,
    heading: HeadingRobust<f32>,
}

/// What one controller step commands, and the path error it saw.
#[derive(Clone, Copy)]
struct Command {
    tau_left: f32,
    tau_right: f32,
    cross_track: f32,
}

impl Controllers {
    /// One sample: the wheel torques for the measured state `s`.
    fn step(&mut self, s: &SpatialState<f32>) -> Command {
        let out = self.follower.follow(DT, s);
        let tau_sum = self.cascade.control(DT, &s.planar(), &out.setpoint);
        let d_tau = self.heading.control(DT, s, &out.heading);
        Command {
            tau_left: 0.5 * (tau_sum - d_tau),
            tau_right: 0.5 * (tau_sum + d_tau),
            cross_track: out.cross_track,
        }
    }
}

/// Instructions of one `follow` call on a copy of `f` (the copy itself is subtracted).
fn follow_cost(ic: &Counter, f: &PathFollower<'static, f32>, s: &SpatialState<f32>) -> u32 {
    ic.instructions(
        || {
            let mut w = *f;
            let w = black_box(&mut w);
            black_box(w.follow(black_box(DT), black_box(s)));
        },
        || {
            let mut w = *f;
            black_box(&mut w);
            black_box((black_box(DT), black_box(s)));
        },
    )
}

/// Instructions of one `control` call of the cascade on a copy of `c`.
fn cascade_cost(ic: &Counter, c: &AdaptiveRobustFuzzy<f32>, s: &State<f32>, sp: &Setpoint<f32>) -> u32 {
    ic.instructions(
        || {
            let mut w = *c;
            let w = black_box(&mut w);
            black_box(w.control(black_box(DT), black_box(s), black_box(sp)));
        },
        || {
            let mut w = *c;
            black_box(&mut w);
            black_box((black_box(DT), black_box(s), black_box(sp)));
        },
    )
}

/// Instructions of one `control` call of the heading law on a copy of `h`.
fn heading_cost(
    ic: &Counter,
    h: &HeadingRobust<f32>,
    s: &SpatialState<f32>,
    sp: &HeadingSetpoint<f32>,
) -> u32 {
    ic.instructions(
        || {
            let mut w = *h;
            let w = black_box(&mut w);
            black_box(w.control(black_box(DT), black_box(s), black_box(sp)));
        },
        || {
            let mut w = *h;
            black_box(&mut w);
            black_box((black_box(DT), black_box(s), black_box(sp)));
        },
    )
}

/// Instructions of one whole controller step on a copy of `c`.
fn step_cost(ic: &Counter, c: &Controllers, s: &SpatialState<f32>) -> u32 {
    ic.instructions(
        || {
            let mut w = *c;
            let w = black_box(&mut w);
            black_box(w.step(black_box(s)));
        },
        || {
            let mut w = *c;
            black_box(&mut w);
            black_box(black_box(s));
        },
    )
}

/// Instructions of the follower's two searches as its next `follow` makes them at `s`: the
/// projection (from the cursor, around the last arc length) and the speed profile (the seek from
/// the projection's piece to the reference's arc length, and the look-ahead from there).
fn follower_parts(ic: &Counter, f: &PathFollower<'static, f32>, s: &SpatialState<f32>) -> [u32; 2] {
    let (st, path, config) = (f.state(), f.path(), f.config());
    // Before the first sample `follow` starts from the path's first piece, at the robot's `x`.
    let (cursor, s_last, x_ref) = match (st.started, path.first()) {
        (true, _) | (false, None) => (st.cursor, st.s, st.x_ref),
        (false, Some(first)) => (first, 0.0, s.x),
    };
    let (p, window) = ([s.px, s.py], config.window);
    let projection = ic.instructions(
        || {
            black_box(path.project_from(
                black_box(cursor),
                black_box(p),
                black_box(s_last),
                black_box(window),
            ));
        },
        || {
            black_box((black_box(cursor), black_box(p), black_box(s_last), black_box(window)));
        },
    );
    let (proj, piece) = path.project_from(cursor, p, s_last, window);
    let (limits, length) = (config.limits(), f.length());
    let s_ref = clamp(proj.s + (x_ref - s.x), 0.0, length);
    let profile = ic.instructions(
        || {
            let q = path.seek(black_box(piece), black_box(s_ref));
            black_box(limits.profile(path, &q, s_ref, length, DT));
        },
        || {
            black_box((black_box(piece), black_box(s_ref)));
        },
    );
    [projection, profile]
}

/// Instructions of one call of `f` at `x` (the argument set-up subtracted).
fn scalar_cost<F: Fn(f32) -> f32>(ic: &Counter, f: F, x: f32) -> u32 {
    ic.instructions(
        || {
            black_box(f(black_box(x)));
        },
        || {
            black_box(black_box(x));
        },
    )
}

fn sin_cos<T: Real>(x: T) -> T {
    let (s, c) = x.sin_cos();
    s + c
}

fn atan2<T: Real>(y: T, x: T) -> T {
    y.atan2(x)
}

fn sqrt<T: Real>(x: T) -> T {
    x.sqrt()
}

/// Out-of-line calls, so that their frames lie below the caller's (stack painting).
#[inline(never)]
fn call_follow(f: &mut PathFollower<'static, f32>, s: &SpatialState<f32>) {
    black_box(f.follow(DT, s));
}

#[inline(never)]
fn call_cascade(c: &mut AdaptiveRobustFuzzy<f32>, s: &State<f32>, sp: &Setpoint<f32>) {
    black_box(c.control(DT, s, sp));
}

#[inline(never)]
fn call_heading(h: &mut HeadingRobust<f32>, s: &SpatialState<f32>, sp: &HeadingSetpoint<f32>) {
    black_box(h.control(DT, s, sp));
}

#[inline(never)]
fn call_step(c: &mut Controllers, s: &SpatialState<f32>) {
    black_box(c.step(s));
}

/// Peak stack bytes of `f` on a copy of `value`.
fn stack_on_copy<V: Copy, F: FnOnce(&mut V)>(value: &V, f: F) -> u32 {
    let mut w = *value;
    icount::stack_bytes(|| f(&mut w)).unwrap_or(u32::MAX)
}

#[entry]
fn main() -> ! {
    exit(run())
}

fn run() -> Result<(), Failure> {
    // Only this function takes the peripherals, once.
    let Some(mut p) = cortex_m::Peripherals::take() else { unreachable!() };
    let dwt_counts = icount::dwt_cyccnt_counts(&mut p.DCB, &mut p.DWT);
    let ic = Counter::calibrate(p.SYST).map_err(Failure::Calibration)?;

    let robot = SpatialParams::<f32>::paper();
    let cascade = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), Params::<f32>::paper())
        .map_err(|e| Failure::Config("cascade", e))?;
    let heading = HeadingRobust::try_new(HeadingRobustConfig::for_belief(robot))
        .map_err(|e| Failure::Config("heading", e))?;
    let config = FollowerConfig { speed: SPEED, ..FollowerConfig::<f32>::paper() };
    let path = Path::FigureEight { center: CENTER, radius: RADIUS, heading: HEADING };
    let follower = PathFollower::try_new(config, path).map_err(|e| Failure::Config("path follower", e))?;
    let mut c = Controllers { follower, cascade, heading };
    let plant = SpatialModel::try_new(robot).map_err(|e| Failure::Config("plant", e))?;

    let mut n_follow = Samples::new("path_follower");
    let mut n_cascade = Samples::new("adaptive_robust_fuzzy");
    let mut n_heading = Samples::new("heading_robust");
    let mut n_step = Samples::new("controller_step");
    let mut n_rk4 = Samples::new("plant_rk4_step");
    let mut n_projection = Samples::new("follower_projection");
    let mut n_profile = Samples::new("follower_speed_profile");
    let mut n_sincos = Samples::new("real_sin_cos(psi)");
    let mut n_atan2 = Samples::new("real_atan2(e;lookahead)");
    let mut n_sqrt = Samples::new("real_sqrt(1+|psi|)");
    let lookahead = c.follower.config().lookahead;
    let mut stack = [0u32; 4];

    hprintln!("t,X,Y,psi,x,theta,tau_left,tau_right,cross_track");
    // From rest at the origin, heading along X (the scenario's `[initial]` defaults).
    let mut s = SpatialState::<f32>::default();
    for k in 0..=STEPS {
        let t = k as f32 * DT;
        let measure = k % MEASURE_EVERY == 0 && k < STEPS;
        if measure || k == STACK_SAMPLE {
            // The setpoints this sample's step gives its cascade and heading law (a copy of the
            // follower computes them exactly as the step will).
            let mut f = c.follower;
            let out = f.follow(DT, &s);
            let planar = s.planar();
            if measure {
                n_follow.push(follow_cost(&ic, &c.follower, &s));
                n_cascade.push(cascade_cost(&ic, &c.cascade, &planar, &out.setpoint));
                n_heading.push(heading_cost(&ic, &c.heading, &s, &out.heading));
                n_step.push(step_cost(&ic, &c, &s));
                let [projection, profile] = follower_parts(&ic, &c.follower, &s);
                n_projection.push(projection);
                n_profile.push(profile);
                n_sincos.push(scalar_cost(&ic, sin_cos, s.psi));
                n_atan2.push(scalar_cost(&ic, |e| atan2(e, lookahead), out.cross_track));
                n_sqrt.push(scalar_cost(&ic, sqrt, 1.0 + s.psi.abs()));
            }
            if k == STACK_SAMPLE {
                stack = [
                    stack_on_copy(&c.follower, |w| call_follow(w, &s)),
                    stack_on_copy(&c.cascade, |w| call_cascade(w, &planar, &out.setpoint)),
                    stack_on_copy(&c.heading, |w| call_heading(w, &s, &out.heading)),
                    stack_on_copy(&c, |w| call_step(w, &s)),
                ];
            }
        }
        let cmd = c.step(&s);
        let (tl, tr) = (cmd.tau_left, cmd.tau_right);
        if !tl.is_finite() || !tr.is_finite() {
            return Err(Failure::NonFiniteTorque { k });
        }
        if k % PRINT_EVERY == 0 {
            hprintln!(
                "{}.{:03},{},{},{},{},{},{},{},{}",
                k / 1000,
                k % 1000,
                s.px,
                s.py,
                s.psi,
                s.x,
                s.theta,
                tl,
                tr,
                cmd.cross_track
            );
        }
        if k == STEPS {
            break;
        }
        // Zero-order hold: the wheel torques are constant over the step.
        let sys = |_t: f32, x: &SpatialState<f32>| plant.derivative(x, tl, tr);
        if measure {
            n_rk4.push(ic.instructions(
                || {
                    black_box(rk4_step(&sys, black_box(t), black_box(&s), black_box(DT)));
                },
                || {
                    black_box((black_box(t), black_box(&s), black_box(DT)));
                },
            ));
        }
        s = rk4_step(&sys, t, &s, DT);
        if !s.is_finite() {
            return Err(Failure::NonFiniteState { k });
        }
        if s.theta.abs() > FALL_ANGLE {
            return Err(Failure::Fall { k, theta: s.theta });
        }
    }

    let (loop_instructions, loop_ticks) = ic.calibration;
    hprintln!(
        "calibration,instructions_per_systick_tick,{},{},{}",
        ic.per_tick(),
        loop_instructions,
        loop_ticks
    );
    let known = ic.instructions(icount::known_block, icount::nothing);
    hprintln!("calibration,known_block,{},{}", icount::KNOWN_BLOCK, known);
    hprintln!("calibration,dwt_cyccnt,{}", if dwt_counts { "counts" } else { "not_emulated" });
    hprintln!("calibration,repetitions,{}", icount::REPS);
    hprintln!("instructions,what,min,median,max,samples");
    for n in [
        &mut n_follow,
        &mut n_cascade,
        &mut n_heading,
        &mut n_step,
        &mut n_rk4,
        &mut n_projection,
        &mut n_profile,
        &mut n_sincos,
        &mut n_atan2,
        &mut n_sqrt,
    ] {
        n.report();
    }
    let names = ["path_follower", "adaptive_robust_fuzzy", "heading_robust", "controller_step"];
    for (name, bytes) in names.iter().zip(stack) {
        hprintln!("stack_bytes,{},{}", name, bytes);
    }
    let sizes = [
        core::mem::size_of_val(&c.follower),
        core::mem::size_of_val(&c.cascade),
        core::mem::size_of_val(&c.heading),
        core::mem::size_of_val(&c),
    ];
    for (name, bytes) in names.iter().zip(sizes) {
        hprintln!("state_bytes,{},{}", name, bytes);
    }
    hprintln!("done,{},{},{},{}", STEPS, s.px, s.py, s.x);
    Ok(())
}

#[exception]
unsafe fn HardFault(ef: &ExceptionFrame) -> ! {
    hprintln!("error: HardFault at pc = {:#010x}", ef.pc());
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}
