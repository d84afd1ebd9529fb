//! The `twip` binary's tests, in one test binary (one link instead of one per file): each module
//! runs the built binary on one area. `cargo test -p twip-cli --test cli [MODULE::]`.

mod cli;
mod cluster;
mod common;
mod compare;
mod excite;
mod fuzz_scenarios;
mod fuzzy_cli;
mod identify;
mod interrupt;
mod plots;
mod report_browser;
mod robustness;
mod study_cli;
mod study_plots;
