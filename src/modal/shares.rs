//! A mode from its eigenpair: its strain-energy shares per element, kinetic-energy shares
//! per node and eigenvalue sensitivities, all finite or a named failure.

use super::energy::Forms;
use super::{mass_times, Mode};
use crate::assemble::System;
use crate::model::{DesignId, NodeId};
use std::collections::HashMap;

/// A mode from its eigenpair: energy shares and sensitivities; what is not finite, and the
/// coordinate where the shape peaks, otherwise.
pub fn describe(
    sys: &System,
    forms: &Forms,
    lambda: f64,
    rigid: bool,
    frequency_error: f64,
    shape: Vec<f64>,
) -> Result<Mode, (&'static str, usize)> {
    let peak = worst_coordinate(&shape);
    let Some(big) = largest(&shape) else {
        return Err(("shape components", peak));
    };
    // Shares are ratios: formed from the shape scaled to a largest component of one, they
    // stay finite whatever the inertias (1e-300 kg*m^2 gives components of 1e150).
    let unit: Vec<f64> = shape.iter().map(|x| x / big).collect();
    let strain = if rigid {
        Vec::new()
    } else {
        strain_shares(sys, forms, &unit)
    };
    let kinetic = kinetic_shares(sys, &unit);
    let sensitivities: Vec<(DesignId, f64)> = (0..sys.dk.len())
        .map(|d| {
            let dl = sys.dk[d].quadratic(&shape) - lambda * sys.dm[d].quadratic(&shape);
            (DesignId(d), dl)
        })
        .collect();
    if !(finite(&strain) && finite(&kinetic)) {
        return Err(("energy shares", peak));
    }
    if !finite(&sensitivities) {
        return Err(("sensitivities", peak));
    }
    Ok(Mode {
        lambda,
        frequency: lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
        rigid_body: rigid,
        frequency_error,
        shape,
        strain_energy: strain,
        kinetic_energy: kinetic,
        sensitivities,
    })
}

fn finite<T>(v: &[(T, f64)]) -> bool {
    v.iter().all(|(_, s)| s.is_finite())
}

/// The largest absolute component, if every component is finite and one is not zero.
fn largest(v: &[f64]) -> Option<f64> {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (m > 0.0 && v.iter().all(|x| x.is_finite())).then_some(m)
}

/// The first component that is not finite, else the largest.
fn worst_coordinate(v: &[f64]) -> usize {
    v.iter().position(|x| !x.is_finite()).unwrap_or_else(|| {
        (0..v.len())
            .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
            .unwrap_or(0)
    })
}

/// Each element's share of `v^T K v`, from its deflections (summed over its parts).
fn strain_shares(sys: &System, forms: &Forms, v: &[f64]) -> Vec<(String, f64)> {
    // Summed through an index map: a linear search per part is quadratic in the model size.
    let mut strain: Vec<(String, f64)> = Vec::new();
    let mut at: HashMap<&str, usize> = HashMap::new();
    for (p, part) in sys.stiffness_parts.iter().enumerate() {
        let e = forms.part(p, v, v);
        let k = *at.entry(part.element.as_str()).or_insert_with(|| {
            strain.push((part.element.clone(), 0.0));
            strain.len() - 1
        });
        strain[k].1 += e;
    }
    let total: f64 = strain.iter().map(|s| s.1).sum();
    if total > 0.0 {
        strain.iter_mut().for_each(|s| s.1 /= total);
    }
    strain.sort_by(|a, b| b.1.total_cmp(&a.1));
    strain
}

/// Each node's share of `v^T M v`.
fn kinetic_shares(sys: &System, v: &[f64]) -> Vec<(NodeId, f64)> {
    // A gear a rigid mesh eliminated keeps its own kinetic energy: over every coordinate.
    let (dofs, v, mv) = match &sys.expansion {
        Some(e) => {
            let v = e.expand(v);
            let mv = e.mass_times(&v);
            (&e.full.dofs, v, mv)
        }
        None => (&sys.dofs.dofs, v.to_vec(), mass_times(sys, v)),
    };
    let nodes = dofs.iter().map(|(n, _)| n.0 + 1).max().unwrap_or(0);
    let mut per_node = vec![None::<f64>; nodes];
    for (i, (node, _)) in dofs.iter().enumerate() {
        *per_node[node.0].get_or_insert(0.0) += v[i] * mv[i];
    }
    let total: f64 = per_node.iter().flatten().sum();
    let mut kinetic: Vec<(NodeId, f64)> = per_node
        .into_iter()
        .enumerate()
        .filter_map(|(n, e)| e.map(|e| (NodeId(n), if total > 0.0 { e / total } else { e })))
        .collect();
    kinetic.sort_by(|a, b| b.1.total_cmp(&a.1));
    kinetic
}
