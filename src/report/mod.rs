//! Reports over `impl Write`: tables for people and JSON for programs. Computes no physics.

pub mod campbell;
pub mod campbell_svg;
pub mod chart;
pub mod compare;
pub mod constraints;
pub mod coupled_modes;
pub mod fig12;
pub mod files;
pub mod matrices;
pub mod modes;
pub mod objective;
pub mod optimization;
pub mod sensitivity;
pub mod simulation;
pub mod study_check;
pub mod study_text;
pub mod svg;
