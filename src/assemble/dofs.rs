//! The numbering of generalized coordinates: node by node in model order, and within a node
//! in [`Axis`] order (axial x, lateral y, lateral z, torsion about x, tilt about y, tilt
//! about z). The paper orders a node `[u, v, psi, w, theta, phi]`, which is
//! `[x, y, tilt_z, z, tilt_y, torsion]` here.

use crate::model::{Axis, DofSet, Model, NodeId, Param};

#[derive(Clone, Debug, PartialEq)]
pub struct DofMap {
    pub set: DofSet,
    /// The node and axis of each coordinate, in order.
    pub dofs: Vec<(NodeId, Axis)>,
    index: Vec<[Option<usize>; 6]>,
    /// Every node's name, so that what reads the matrices can name a coordinate.
    names: Vec<String>,
    /// The coordinates rigid meshes eliminated, in the order of the full set.
    eliminated: Vec<Eliminated>,
}

/// A coordinate a rigid mesh eliminated: a combination of the coordinates kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Eliminated {
    pub node: NodeId,
    pub axis: Axis,
    /// The rigid mesh whose constraint eliminated it.
    pub mesh: String,
    /// `q = sum c_j q_j` over kept coordinates `j`, each `c_j` with its design derivatives.
    pub terms: Vec<(usize, Param)>,
}

/// A physical coordinate in the coordinates a system keeps: itself, or what a rigid mesh
/// made of it.
#[derive(Clone, Debug, PartialEq)]
pub enum Coordinate {
    Kept(usize),
    Combination(Vec<(usize, Param)>),
}

impl DofMap {
    /// Torsional: torsion at every node. Planar: lateral y, z and torsion at every node, plus
    /// the two tilts at the nodes of shafts (beam bending needs the slopes). Spatial: all six.
    pub fn new(model: &Model, set: DofSet) -> DofMap {
        let mut beam_node = vec![false; model.nodes.len()];
        for s in &model.shafts {
            for n in &s.nodes {
                beam_node[n.0] = true;
            }
        }
        let mut dofs = Vec::new();
        let mut index = vec![[None; 6]; model.nodes.len()];
        for (i, idx) in index.iter_mut().enumerate() {
            for ax in Axis::ALL {
                let keep = set.axes().contains(&ax)
                    || (set == DofSet::Planar
                        && beam_node[i]
                        && matches!(ax, Axis::TiltY | Axis::TiltZ));
                if keep {
                    idx[ax.index()] = Some(dofs.len());
                    dofs.push((NodeId(i), ax));
                }
            }
        }
        let names = model.nodes.iter().map(|n| n.name.clone()).collect();
        DofMap {
            set,
            dofs,
            index,
            names,
            eliminated: Vec::new(),
        }
    }

    /// The coordinates `kept` (by index in this map) renumbered in order, the others
    /// described by `eliminated`, whose terms are in the new numbering.
    pub fn reduced(&self, kept: &[bool], eliminated: Vec<Eliminated>) -> DofMap {
        let mut index = vec![[None; 6]; self.index.len()];
        let mut dofs = Vec::new();
        for (&(node, axis), _) in self.dofs.iter().zip(kept).filter(|(_, k)| **k) {
            index[node.0][axis.index()] = Some(dofs.len());
            dofs.push((node, axis));
        }
        DofMap {
            set: self.set,
            dofs,
            index,
            names: self.names.clone(),
            eliminated,
        }
    }

    /// What rigid meshes eliminated (empty without them).
    pub fn eliminated(&self) -> &[Eliminated] {
        &self.eliminated
    }

    /// A node's coordinate along `axis`, kept or eliminated; `None` where the set has none.
    pub fn coordinate(&self, node: NodeId, axis: Axis) -> Option<Coordinate> {
        if let Some(i) = self.get(node, axis) {
            return Some(Coordinate::Kept(i));
        }
        let e = self
            .eliminated
            .iter()
            .find(|e| e.node == node && e.axis == axis)?;
        Some(Coordinate::Combination(e.terms.clone()))
    }

    /// Coordinate `i` in words: "`rotor` (torsion)".
    pub fn describe(&self, i: usize) -> String {
        match self.dofs.get(i) {
            Some(&(node, axis)) => format!("`{}` ({})", self.node_name(node), axis.name()),
            None => format!("coordinate {i}"),
        }
    }

    pub fn node_name(&self, node: NodeId) -> &str {
        self.names.get(node.0).map_or("?", String::as_str)
    }

    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    pub fn get(&self, node: NodeId, axis: Axis) -> Option<usize> {
        self.index.get(node.0)?[axis.index()]
    }

    /// The six coordinates of a node, `None` where the set does not keep one.
    pub fn node(&self, node: NodeId) -> [Option<usize>; 6] {
        self.index.get(node.0).copied().unwrap_or([None; 6])
    }
}
