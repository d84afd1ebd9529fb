//! What the controllers' internal signals are, for the internals figure: which signals share a
//! panel, the panel's axis label (what the signals are, in words, and their one unit) and each
//! signal's legend name.
//!
//! The names are those the core controllers report (`Telemetry::signal_names`, written into the
//! trajectory after the fixed columns); their units are documented next to the core's terms. The
//! table lives here, beside the figure, rather than as a `signal_units()` in the core: the units
//! are only needed for drawing, the trajectory (and so `trajectory.csv`) carries names only, and
//! one name does not always mean one unit: `rho_hat` is a mass bound in the cascade (`u` is
//! added to `π1`) but a bound on the whole parameter error `‖π − π0‖` (mixed units) in Spong's
//! full law. So a group may be limited to the kinds it describes.
//!
//! Every panel holds one unit. A name no group lists (a custom kind's signal) gets a panel of
//! its own labelled with the bare name: nothing is claimed about it.

/// One panel of the internals figure.
#[derive(Debug)]
pub struct Group {
    /// The kinds whose signals these are (empty: any kind reporting these names).
    pub kinds: &'static [&'static str],
    /// `(column, legend name)` in drawing order.
    pub members: &'static [(&'static str, &'static str)],
    /// The symbol on the axis (before the unit).
    pub symbol: &'static str,
    /// The one unit of every member (`–` for a dimensionless signal).
    pub unit: &'static str,
    /// What the signals are, in words (the panel's caption).
    pub what: &'static str,
}

impl Group {
    /// The axis label: the symbol, then the unit in brackets.
    #[must_use]
    pub fn axis_label(&self) -> String {
        format!("{} [{}]", self.symbol, self.unit)
    }

    /// The legend name of `column` (the column itself when it is not a member).
    #[must_use]
    pub fn legend<'a>(&self, column: &'a str) -> &'a str {
        self.members.iter().find(|(c, _)| *c == column).map_or(column, |(_, l)| l)
    }

    fn applies_to(&self, kind: Option<&str>) -> bool {
        self.kinds.is_empty() || kind.is_some_and(|k| self.kinds.contains(&k))
    }
}

/// The unit of a dimensionless signal.
const NONE: &str = "–";
/// The "unit" of a norm over components in different SI units (π's kg, kg·m, kg·m², N·m).
const MIXED: &str = "mixed SI";

const CASCADE: &[&str] = &["adaptive_robust_fuzzy", "slotine_li"];
const SPONG: &[&str] = &["robust"];

/// A group of one signal.
const fn one(
    kinds: &'static [&'static str],
    member: &'static [(&'static str, &'static str)],
    symbol: &'static str,
    unit: &'static str,
    what: &'static str,
) -> Group {
    Group { kinds, members: member, symbol, unit, what }
}

/// Every group, the kind-specific ones first.
pub const GROUPS: &[Group] = &[
    // The paper's cascade (and its Slotine–Li twin): the outer loop on the balance point.
    one(CASCADE, &[("rho_hat", "ρ̂")], "ρ̂", "kg", "adaptive bound ρ̂ of the robust term (|u| ≤ ρ̂)"),
    one(CASCADE, &[("u", "u")], "u", "kg", "robust term u, added to π1 in F = ÿ_r (π1 + u) − k σ"),
    // Spong's full law on both rows: w and ρ̂ live in the space of the four parameters π.
    one(
        SPONG,
        &[("rho_hat", "ρ̂")],
        "ρ̂",
        MIXED,
        "adaptive bound ρ̂ on the parameter error ‖π − π0‖ (π in kg, kg·m, kg·m², N·m)",
    ),
    one(SPONG, &[("w_norm", "‖w‖")], "‖w‖", MIXED, "‖w‖, w = Yᵀσ: drives the robust term and ρ̂"),
    one(SPONG, &[("sigma_x", "σ_x")], "σ_x", "m/s", "sliding variable of the x row, σ_x = x̃' + Λ11 x̃"),
    one(SPONG, &[("sigma_theta", "σ_θ")], "σ_θ", "rad/s", "sliding variable of the θ row, σ_θ = θ' + Λ22 θ"),
    one(SPONG, &[("f_x", "F_x")], "F_x", "N", "generalized force on the x row"),
    one(SPONG, &[("f_theta", "F_θ")], "F_θ", "N·m", "generalized torque on the θ row"),
    one(SPONG, &[("pi4_hat", "π̂4")], "π̂4", "N·m", "estimate of π4 = Mp g l"),
    // Names with one meaning wherever they appear.
    one(
        &[],
        &[("theta_ref", "θ_ref")],
        "θ_ref",
        "rad",
        "tilt reference θ_ref of the outer loop (the tilt θ in grey)",
    ),
    one(&[], &[("y_tilde", "ỹ")], "ỹ", "m", "balance-point error ỹ = x + h0 θ − x_ref"),
    one(&[], &[("sigma", "σ")], "σ", "m/s", "sliding variable σ = ỹ' + λ ỹ"),
    one(&[], &[("w", "w")], "w", "m²/s³", "w = ÿ_r σ: drives the robust term and ρ̂"),
    one(&[], &[("force", "F")], "F", "N", "outer-loop force F"),
    one(
        &[],
        &[("pi1_hat", "π̂1")],
        "π̂1",
        "kg",
        "estimate of π1 = Mw + Mp + Jw/r² (the nominal value unless the law adapts it)",
    ),
    Group {
        kinds: &[],
        members: &[("e_n", "e_n = e / E"), ("de_n", "de_n = de / DE"), ("u_n", "u_n = τ / U")],
        symbol: "e_n, de_n, u_n",
        unit: NONE,
        what: "the Table 1 fuzzy law's inputs and output, normalized",
    },
    Group {
        kinds: &[],
        members: &[("w1", "w1 strongest"), ("w2", "w2 second"), ("w3", "w3 third"), ("w4", "w4 fourth")],
        symbol: "w1, w2, ...",
        unit: NONE,
        what: "firing strengths (0 to 1) of the strongest fuzzy rules",
    },
    // State feedback (lqr, dlqr, pole_placement).
    Group {
        kinds: &[],
        members: &[
            ("tau_x", "from x"),
            ("tau_theta", "from θ"),
            ("tau_x_dot", "from dx/dt"),
            ("tau_theta_dot", "from dθ/dt"),
        ],
        symbol: "τ terms",
        unit: "N·m",
        what: "state-feedback torque terms −K_i (s_i − s_ref,i); they sum to τ",
    },
    // Cascade PID.
    one(&[], &[("e", "e")], "e", "rad", "tilt error e = θ − θ_ref"),
    Group {
        kinds: &[],
        members: &[("p_term", "P"), ("i_term", "I"), ("d_term", "D"), ("tau_unsat", "τ before the limit")],
        symbol: "τ terms",
        unit: "N·m",
        what: "PID terms and their sum before the torque limit",
    },
    one(&[], &[("d_filtered", "d")], "d", "rad/s", "filtered tilt rate d (the D term's input)"),
    // PD + fuzzy.
    Group {
        kinds: &[],
        members: &[("tau_pd", "PD part"), ("tau_fuzzy", "fuzzy part")],
        symbol: "τ parts",
        unit: "N·m",
        what: "the torque's PD part and fuzzy part",
    },
    // Partial feedback linearization: θ'' = f + g τ.
    Group {
        kinds: &[],
        members: &[("v", "v commanded"), ("f", "f drift")],
        symbol: "v, f",
        unit: "rad/s²",
        what: "tilt accelerations: commanded v and drift f (θ'' = f + g τ)",
    },
    one(&[], &[("g", "g")], "g", "rad/(s²·N·m)", "input gain g of θ'' = f + g τ"),
    // Takagi–Sugeno.
    Group {
        kinds: &[],
        members: &[("h_neg", "rule at −θ_m"), ("h_zero", "rule at 0"), ("h_pos", "rule at +θ_m")],
        symbol: "h",
        unit: NONE,
        what: "normalized rule weights (0 to 1, sum 1)",
    },
    // An identification experiment's torque ([excitation], any closed-loop kind).
    one(
        &[],
        &[("tau_excitation", "τ_exc")],
        "τ_exc",
        "N·m",
        "excitation torque added to the controller's command (PRBS + multisine)",
    ),
    // The Lyapunov monitor's columns (any kind, `[lyapunov]` in the scenario).
    one(&[], &[("V", "V")], "V", "J", "Lyapunov function V"),
    Group {
        kinds: &[],
        members: &[("V_dot", "dV/dt"), ("V_dot_bound", "bound (eq 2.15)")],
        symbol: "dV/dt",
        unit: "W",
        what: "dV/dt and its bound (eq 2.15)",
    },
    one(&[], &[("x_norm", "‖x‖")], "‖x‖", MIXED, "norm of the error state"),
];

/// The group of `column` for a run of controller `kind` (`None`: unknown kind).
#[must_use]
pub fn group_of(kind: Option<&str>, column: &str) -> Option<&'static Group> {
    GROUPS.iter().find(|g| g.applies_to(kind) && g.members.iter().any(|(c, _)| *c == column))
}
