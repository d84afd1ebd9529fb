//! Linear control design helpers (controllability, discretization, Riccati, pole placement). Under construction.
