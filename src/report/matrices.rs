//! Matrix Market files of the assembled matrices and their derivatives, and the DOF map as
//! CSV, so that the matrices can be cross-checked in other tools.

use crate::assemble::{DofMap, Entries};
use crate::model::Model;
use std::collections::BTreeMap;
use std::io::{self, Write};

/// A real general coordinate matrix, entries summed, in column-major order, 1-based.
pub fn matrix_market(n: usize, e: &Entries, comment: &str, out: &mut dyn Write) -> io::Result<()> {
    let mut sum: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    for &(i, j, v) in &e.0 {
        *sum.entry((j, i)).or_insert(0.0) += v;
    }
    sum.retain(|_, v| *v != 0.0);
    writeln!(out, "%%MatrixMarket matrix coordinate real general")?;
    for line in comment.lines() {
        writeln!(out, "% {line}")?;
    }
    writeln!(out, "{n} {n} {}", sum.len())?;
    for ((j, i), v) in sum {
        writeln!(out, "{} {} {v:e}", i + 1, j + 1)?;
    }
    Ok(())
}

/// Dense matrices (the motor's) in the same format.
pub fn matrix_market_dense(m: &[Vec<f64>], comment: &str, out: &mut dyn Write) -> io::Result<()> {
    let mut e = Entries::default();
    for (i, row) in m.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            e.0.push((i, j, *v));
        }
    }
    matrix_market(m.len(), &e, comment, out)
}

/// `index,node,axis` with the 1-based index of the Matrix Market files.
pub fn dof_csv(model: &Model, dofs: &DofMap, out: &mut dyn Write) -> io::Result<()> {
    writeln!(out, "index,node,axis")?;
    for (k, (node, axis)) in dofs.dofs.iter().enumerate() {
        writeln!(
            out,
            "{},{},{}",
            k + 1,
            model.nodes[node.0].name,
            axis.name()
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_duplicates_and_counts_one_based() {
        let e = Entries(vec![(0, 0, 1.0), (1, 0, 2.0), (0, 0, 0.5), (1, 1, 0.0)]);
        let mut out = Vec::new();
        matrix_market(2, &e, "test", &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(
            text,
            "%%MatrixMarket matrix coordinate real general\n% test\n2 2 2\n1 1 1.5e0\n2 1 2e0\n"
        );
    }
}
