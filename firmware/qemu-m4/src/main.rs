//! twip on a Cortex-M4F: the paper's adaptive-robust + fuzzy cascade balancing and driving an f32
//! model of the robot, the whole closed loop on the target (QEMU `mps2-an386`).
//!
//! - Controller: `AdaptiveRobustFuzzy<f32>` with `CascadeConfig::paper(20, 20)`, nominal
//!   parameters `Params::paper()`, sampled every `DT` = 1 ms.
//! - Plant: `Model<f32>` with the same (true = nominal) parameters, integrated by the core's
//!   `rk4_step` with one step of `DT` per sample, the torque held in between (zero-order hold),
//!   exactly as `twip_sim::simulate` does on the host in f64.
//! - Task: `Reference::paper()` (minimum jerk 0 → 10 m in 8 s), from rest, for `STEPS` samples.
//!
//! Output over semihosting (QEMU's stdout), in this order:
//! 1. `t,x,theta,x_dot,theta_dot,tau` and one CSV row every `PRINT_EVERY` samples (10 ms),
//!    including t = 0 and the last sample;
//! 2. `calibration,...` lines describing the instruction counter (see `icount`);
//! 3. `instructions,<what>,<min>,<median>,<max>,<samples>`: instructions per call, measured at
//!    every `MEASURE_EVERY`-th sample along the closed-loop trajectory. The other controllers of
//!    the core (the literal law, the fuzzy loop and the baselines: LQR, cascade PID, PD + fuzzy,
//!    feedback linearization, Takagi–Sugeno) run in shadow: they see the same measured states
//!    every sample, their torques are discarded (alone, the literal law falls and the fuzzy loop
//!    does not track position; the baselines would each make their own trajectory);
//! 4. `stack_bytes,<controller>,<bytes>`: peak stack of one `control` call;
//! 5. `state_bytes,<controller>,<bytes>`: the size of the controller value (settings and state);
//! 6. `done,<samples>,<final x>`.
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
use twip_core::control::feedback_linearization::{FeedbackLinearization, FeedbackLinearizationConfig};
use twip_core::control::literal::{Mode, RobustConfig, RobustController};
use twip_core::control::lqr::{StateFeedback, StateFeedbackConfig};
use twip_core::control::pd_fuzzy::{PdFuzzy, PdFuzzyConfig};
use twip_core::control::pid::{CascadePid, PidConfig};
use twip_core::control::spong::RobustGains;
use twip_core::control::takagi_sugeno::{TakagiSugeno, TakagiSugenoDesign};
use twip_core::design::{DEFAULT_POLES, LqrWeights};
use twip_core::fuzzy::FuzzyBalance;
use twip_core::integrate::rk4_step;
use twip_core::{Controller, Model, Params, Real, Reference, Setpoint, State, linearize};

use twip_firmware_qemu_m4::icount::{self, Counter};
use twip_firmware_qemu_m4::{Failure, exit};

/// Control period and integrator step [s].
const DT: f32 = 1e-3;
/// Samples after the initial one: 10 s of simulated time (the whole 8 s move and 2 s at the target).
const STEPS: u32 = 10_000;
/// A CSV row every 10 samples (10 ms).
const PRINT_EVERY: u32 = 10;
/// Instruction counts at every 10th sample: 1000 samples spread over the whole run.
const MEASURE_EVERY: u32 = 10;
const SAMPLES: usize = (STEPS / MEASURE_EVERY) as usize;
/// The run counts as a fall past this tilt [rad] (the simulator's default `fall_angle`).
const FALL_ANGLE: f32 = core::f32::consts::FRAC_PI_2;
/// The controllers measured, in the order of the stack and size reports.
const NAMES: [&str; 9] = [
    "adaptive_robust_fuzzy",
    "robust_projection",
    "robust_plus_fuzzy",
    "fuzzy_balance",
    "lqr",
    "pid",
    "pd_fuzzy",
    "feedback_linearization",
    "takagi_sugeno",
];
/// The sample whose `control` calls are measured for stack use (mid-move).
const STACK_SAMPLE: u32 = 4000;

/// Per-call instruction counts, one per measured sample.
type Samples = twip_firmware_qemu_m4::Samples<SAMPLES>;

/// Instructions of one `control` call on a copy of `c` (the copy itself is subtracted).
fn control_cost<C: Controller<f32> + Clone>(ic: &Counter, c: &C, s: &State<f32>, sp: &Setpoint<f32>) -> u32 {
    ic.instructions(
        || {
            let mut w = c.clone();
            let w = black_box(&mut w);
            black_box(w.control(black_box(DT), black_box(s), black_box(sp)));
        },
        || {
            let mut w = c.clone();
            black_box(&mut w);
            black_box((black_box(DT), black_box(s), black_box(sp)));
        },
    )
}

/// Instructions of one call of the scalar function `f` (through the core's [`Real`]) at `x`.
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

/// `twip_core::trig::sin_cos`: the polynomials the model and the controllers use near the upright.
fn trig_sin_cos<T: Real>(x: T) -> T {
    let (s, c) = twip_core::trig::sin_cos(x);
    s + c
}

fn asin<T: Real>(x: T) -> T {
    x.asin()
}

fn sqrt<T: Real>(x: T) -> T {
    x.sqrt()
}

fn min<T: Real>(x: T) -> T {
    x.min(T::one())
}

/// One `control` call, out of line so that its frame lies below the caller's (stack painting).
#[inline(never)]
fn call_control<C: Controller<f32>>(c: &mut C, s: &State<f32>, sp: &Setpoint<f32>) -> f32 {
    c.control(DT, s, sp)
}

/// Peak stack bytes of one `control` call on a copy of `c`.
fn control_stack<C: Controller<f32> + Clone>(c: &C, s: &State<f32>, sp: &Setpoint<f32>) -> u32 {
    let mut w = c.clone();
    icount::stack_bytes(|| {
        black_box(call_control(&mut w, s, sp));
    })
    .unwrap_or(u32::MAX)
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

    let nominal = Params::<f32>::paper();
    let mut cascade = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), nominal)
        .map_err(|e| Failure::Config("cascade", e))?;
    let robust = |mode| {
        let config = RobustConfig { gains: RobustGains::diag(20.0), adapt: None, slotine_li: None, mode };
        RobustController::try_new(config, nominal, FuzzyBalance::paper())
            .map_err(|e| Failure::Config("robust", e))
    };
    let mut projection = robust(Mode::Projection)?;
    let mut plus_fuzzy = robust(Mode::PlusFuzzy)?;
    let mut fuzzy = FuzzyBalance::<f32>::paper();
    // The baselines of docs/CONTROLLERS.md with the core's design defaults (those of their
    // scenario kinds), designed once at start-up in f64 on the nominal model (software floating
    // point here; any stabilizing gain costs the same per step).
    let design = Model::try_new(Params::<f64>::paper()).map_err(|e| Failure::Config("design model", e))?;
    let lqr_design = LqrWeights::default().lqr(&linearize(&design)).map_err(|e| Failure::Design("lqr", e))?;
    let mut lqr_c = StateFeedback::try_new(StateFeedbackConfig::from_f64(lqr_design.k))
        .map_err(|e| Failure::Config("lqr", e))?;
    let mut pid = CascadePid::try_new(PidConfig::<f32>::paper()).map_err(|e| Failure::Config("pid", e))?;
    let mut pd_fuzzy =
        PdFuzzy::try_new(PdFuzzyConfig::<f32>::paper()).map_err(|e| Failure::Config("pd_fuzzy", e))?;
    let fl_config = FeedbackLinearizationConfig::place(&design, DEFAULT_POLES)
        .map_err(|e| Failure::Design("feedback_linearization", e))?;
    let mut fl = FeedbackLinearization::try_new(fl_config, nominal)
        .map_err(|e| Failure::Config("feedback_linearization", e))?;
    let ts_config =
        TakagiSugenoDesign::default().config(&design).map_err(|e| Failure::Design("takagi_sugeno", e))?;
    let mut ts = TakagiSugeno::try_new(ts_config).map_err(|e| Failure::Config("takagi_sugeno", e))?;
    let plant = Model::try_new(Params::<f32>::paper()).map_err(|e| Failure::Config("plant", e))?;
    let reference = Reference::<f32>::paper();

    let mut n_cascade = Samples::new("adaptive_robust_fuzzy");
    let mut n_projection = Samples::new("robust_projection");
    let mut n_plus_fuzzy = Samples::new("robust_plus_fuzzy");
    let mut n_fuzzy = Samples::new("fuzzy_balance");
    let mut n_lqr = Samples::new("lqr");
    let mut n_pid = Samples::new("pid");
    let mut n_pd_fuzzy = Samples::new("pd_fuzzy");
    let mut n_fl = Samples::new("feedback_linearization");
    let mut n_ts = Samples::new("takagi_sugeno");
    let mut n_reference = Samples::new("reference_min_jerk");
    let mut n_rk4 = Samples::new("plant_rk4_step");
    let mut n_sincos = Samples::new("real_sin_cos(theta)");
    let mut n_trig = Samples::new("trig_sin_cos(theta)");
    let mut n_asin = Samples::new("real_asin(theta)");
    let mut n_sqrt = Samples::new("real_sqrt(1+theta)");
    let mut n_min = Samples::new("real_min(theta;1)");
    let mut stack = [0u32; 9];

    hprintln!("t,x,theta,x_dot,theta_dot,tau");
    let mut s = State::<f32>::upright();
    for k in 0..=STEPS {
        let t = k as f32 * DT;
        let sp = reference.at(t);
        let measure = k % MEASURE_EVERY == 0 && k < STEPS;
        if measure {
            n_cascade.push(control_cost(&ic, &cascade, &s, &sp));
            n_projection.push(control_cost(&ic, &projection, &s, &sp));
            n_plus_fuzzy.push(control_cost(&ic, &plus_fuzzy, &s, &sp));
            n_fuzzy.push(control_cost(&ic, &fuzzy, &s, &sp));
            n_lqr.push(control_cost(&ic, &lqr_c, &s, &sp));
            n_pid.push(control_cost(&ic, &pid, &s, &sp));
            n_pd_fuzzy.push(control_cost(&ic, &pd_fuzzy, &s, &sp));
            n_fl.push(control_cost(&ic, &fl, &s, &sp));
            n_ts.push(control_cost(&ic, &ts, &s, &sp));
            n_reference.push(ic.instructions(
                || {
                    black_box(reference.at(black_box(t)));
                },
                || {
                    black_box(black_box(t));
                },
            ));
            n_sincos.push(scalar_cost(&ic, sin_cos, s.theta));
            n_trig.push(scalar_cost(&ic, trig_sin_cos, s.theta));
            n_asin.push(scalar_cost(&ic, asin, s.theta));
            n_sqrt.push(scalar_cost(&ic, sqrt, 1.0 + s.theta));
            n_min.push(scalar_cost(&ic, min, s.theta));
        }
        if k == STACK_SAMPLE {
            stack = [
                control_stack(&cascade, &s, &sp),
                control_stack(&projection, &s, &sp),
                control_stack(&plus_fuzzy, &s, &sp),
                control_stack(&fuzzy, &s, &sp),
                control_stack(&lqr_c, &s, &sp),
                control_stack(&pid, &s, &sp),
                control_stack(&pd_fuzzy, &s, &sp),
                control_stack(&fl, &s, &sp),
                control_stack(&ts, &s, &sp),
            ];
        }
        let tau = cascade.control(DT, &s, &sp);
        // The shadows: same measurements, torques discarded.
        black_box(projection.control(DT, &s, &sp));
        black_box(plus_fuzzy.control(DT, &s, &sp));
        black_box(fuzzy.control(DT, &s, &sp));
        black_box(lqr_c.control(DT, &s, &sp));
        black_box(pid.control(DT, &s, &sp));
        black_box(pd_fuzzy.control(DT, &s, &sp));
        black_box(fl.control(DT, &s, &sp));
        black_box(ts.control(DT, &s, &sp));
        if !tau.is_finite() {
            return Err(Failure::NonFiniteTorque { k });
        }
        if k % PRINT_EVERY == 0 {
            hprintln!("{}.{:03},{},{},{},{},{}", k / 1000, k % 1000, s.x, s.theta, s.x_dot, s.theta_dot, tau);
        }
        if k == STEPS {
            break;
        }
        // Zero-order hold: the torque is constant over the step.
        let sys = |_t: f32, x: &State<f32>| plant.derivative(x, tau);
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
        &mut n_cascade,
        &mut n_projection,
        &mut n_plus_fuzzy,
        &mut n_fuzzy,
        &mut n_lqr,
        &mut n_pid,
        &mut n_pd_fuzzy,
        &mut n_fl,
        &mut n_ts,
        &mut n_reference,
        &mut n_rk4,
        &mut n_sincos,
        &mut n_trig,
        &mut n_asin,
        &mut n_sqrt,
        &mut n_min,
    ] {
        n.report();
    }
    for (name, bytes) in NAMES.iter().zip(stack) {
        hprintln!("stack_bytes,{},{}", name, bytes);
    }
    let sizes = [
        core::mem::size_of_val(&cascade),
        core::mem::size_of_val(&projection),
        core::mem::size_of_val(&plus_fuzzy),
        core::mem::size_of_val(&fuzzy),
        core::mem::size_of_val(&lqr_c),
        core::mem::size_of_val(&pid),
        core::mem::size_of_val(&pd_fuzzy),
        core::mem::size_of_val(&fl),
        core::mem::size_of_val(&ts),
    ];
    for (name, bytes) in NAMES.iter().zip(sizes) {
        hprintln!("state_bytes,{},{}", name, bytes);
    }
    hprintln!("done,{},{}", STEPS, s.x);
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
