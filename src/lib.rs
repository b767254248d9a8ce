//! drivec: the compiler and toolchain of the `.drive` language for electromechanical drive
//! trains. This crate is the pure core; `src/main.rs` is the command line around it.
//! ARCHITECTURE.md describes the pipeline.

pub mod ad;
pub mod assemble;
pub mod codes;
pub mod diag;
pub mod elab;
pub mod generate;
pub mod linalg;
pub mod linearize;
pub mod modal;
pub mod model;
pub mod objective;
pub mod ode;
pub mod optimize;
pub mod report;
pub mod simulate;
pub mod source;
pub mod stdlib;
pub mod study_check;
pub mod suggest;
pub mod syntax;
pub mod units;
