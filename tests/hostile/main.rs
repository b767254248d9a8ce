//! The hostile suite: careless and hostile input through the `drivec` binary, one module per
//! class of issue 13. Every case asserts its exit code and diagnostic code, no panic, no hang,
//! and that no file other than its outputs changed (`harness.rs`). Each module's test prints
//! its count per class.

#[allow(dead_code)] // each class uses its part of the builder
mod harness;

mod constraints;
mod deep;
mod failures;
mod files;
mod numerics;
mod objectives;
mod reject;
mod resimulate;
mod text;

/// The tutorial drive: a motor, a coupling, a fan; its simulation takes a few milliseconds.
pub const TWO_INERTIA: &str = include_str!("../../examples/two_inertia.drive");
/// The paper's study drive: double cage, safety shaft, helical and planetary stages.
pub const PAPER_STUDY: &str = include_str!("../../examples/paper_study.drive");
/// A planetary stage with its planets.
pub const PLANETARY: &str = include_str!("../../examples/planetary.drive");

/// `TWO_INERTIA` with its first `until = 3 s` replaced (to keep runs short).
pub fn two_inertia_until(until: &str) -> String {
    TWO_INERTIA.replacen("until = 3 s", &format!("until = {until}"), 1)
}
