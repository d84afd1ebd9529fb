//! The built-in default scenario has one home inside this crate (`src/scenario/fig4.toml`, compiled
//! in by `include_str!`, so the crate packages and builds on its own); the repository's shipped
//! `scenarios/fig4.toml` must stay a byte-identical copy of it.

use std::path::PathBuf;
use twip_sim::scenario::DEFAULT_SCENARIO;

#[test]
fn the_shipped_fig4_is_the_built_in_default_byte_for_byte() {
    let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig4.toml");
    let text = std::fs::read(&shipped).unwrap_or_else(|e| panic!("{}: {e}", shipped.display()));
    assert!(
        text == DEFAULT_SCENARIO.as_bytes(),
        "scenarios/fig4.toml differs from the built-in default crates/twip-sim/src/scenario/fig4.toml; \
         edit both (`twip` with no arguments runs the built-in one)"
    );
}

#[test]
fn the_built_in_default_is_the_papers_fig4_and_validates() {
    let sc = twip_sim::Scenario::default_with(&[]).unwrap();
    assert!(sc.name.starts_with("Fig. 4:"), "{}", sc.name);
    assert_eq!(sc.text, DEFAULT_SCENARIO);
}
