//! Words for objective values shared by the reports: what a value is, what it was normalized
//! by, and how the largest one reads. Normalized values are relative, never in an output's unit.

use crate::objective::{Measure, NormalizedBy, ObjectiveValue};

/// What the largest value of `values` is, for "largest ...: X -> Y": `peak` (its |P|),
/// `peak |P| / reference`, `integral of P^2`, `integral of (P / reference)^2`.
pub fn worst_name(values: &[ObjectiveValue]) -> &'static str {
    let first = values.first();
    let normalized = first.is_some_and(|v| v.normalized.is_some());
    match (first.map(|v| v.kind), normalized) {
        (Some(Measure::Integral), false) => "integral of P^2",
        (Some(Measure::Integral), true) => "integral of (P / reference)^2",
        (_, false) => "peak",
        (_, true) => "peak |P| / reference",
    }
}

/// The unit of the largest value as `worst_name` reads it: the output's for a peak, none
/// when normalized, psi's for an integral.
pub fn worst_unit(values: &[ObjectiveValue]) -> String {
    match values.first() {
        None => String::new(),
        Some(v) if v.kind == Measure::Integral => v.psi_unit.clone(),
        Some(v) if v.normalized.is_some() => "1".into(),
        Some(v) => v.unit.clone(),
    }
}

/// `|P| / reference` of a normalized peak, the integral (normalized or not) of an integral.
pub fn relative(v: &ObjectiveValue) -> f64 {
    match v.kind {
        Measure::Peak => v.psi.max(0.0).sqrt(),
        Measure::Integral => v.psi,
    }
}

/// One line per pair of a normalized objective: its reference and where it comes from.
/// Nothing when the objective is not normalized.
pub fn references(values: &[ObjectiveValue]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for v in values {
        let Some(n) = &v.normalized else { continue };
        if seen.contains(&v.label.as_str()) {
            continue;
        }
        seen.push(&v.label);
        let by = match n.by {
            NormalizedBy::Start => "its largest |P| in the window at the start",
            NormalizedBy::Declared => "declared in `normalize`",
        };
        out.push(format!(
            "  {}: reference {:.6e} {} ({by})",
            v.label, n.reference, v.unit
        ));
    }
    out
}

/// `over 0 s .. 1.5 s`: the window of a value.
pub fn window_text(v: &ObjectiveValue) -> String {
    format!("over {} s .. {} s", v.window.0, v.window.1)
}
