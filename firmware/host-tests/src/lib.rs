//! The host side of the firmware in `firmware/qemu-m4`: no library code, only the test
//! `tests/firmware_qemu.rs` (`cargo test -p twip-firmware-tests -- --nocapture`), which builds the
//! firmware, runs it in QEMU and compares it with the host simulator (`docs/EMBEDDED.md`).
