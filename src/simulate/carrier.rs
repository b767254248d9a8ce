//! The part of M, C and K that turns with the carriers of planetary sets (ARCHITECTURE.md, "Planets in the carrier's
//! turning frame"):
//! the planets' position angles are `gamma_k0 + phi_carrier`, with `phi_carrier` the carrier's
//! torsion coordinate, so these matrices depend on the state. They follow the carrier angles
//! of each evaluation (cached while the angles stay the same), with their exact rates
//! d/d(phi_carrier) for the Jacobian and their design derivatives for the sensitivities:
//! from their trigonometric fit (`carrier/fit.rs`) when it is confirmed, re-assembled
//! otherwise. Zero entries are kept, so the pattern does not change with the angle.

mod fit;

use crate::assemble::{self, AssembleError, Entries, Scope, System, Which};
use crate::model::*;
use std::cell::RefCell;

pub struct Carriers {
    model: Model,
    set: DofSet,
    vary: Vec<DesignId>,
    /// The torsion coordinate of each set's carrier.
    pub coordinates: Vec<usize>,
    /// The matrices as trigonometric polynomials of the angles, when that form is confirmed.
    fit: Option<fit::Fit>,
    /// Per set, the rows of its rates ([`rate_rows`]): the pattern does not turn, so they are
    /// found once instead of sorted at every factorization.
    pub rows: std::rc::Rc<Vec<Vec<usize>>>,
    cache: RefCell<Option<(Vec<f64>, std::rc::Rc<System>)>>,
}

impl Carriers {
    /// `None` when nothing turns: no planetary set, or the torsional DOF set, where a planet's
    /// position angle enters no matrix (it sets only the directions of transverse
    /// coordinates, which that set does not have). Re-assembling the paper's study at every
    /// evaluation for matrices equal to the round-off took 90 % of its simulation.
    pub fn new(
        model: &Model,
        set: DofSet,
        dofs: &assemble::DofMap,
        vary: &[DesignId],
    ) -> Result<Option<Carriers>, AssembleError> {
        if model.planetaries.is_empty() || set == DofSet::Torsional {
            return Ok(None);
        }
        let coordinates = model
            .planetaries
            .iter()
            .map(|p| {
                dofs.get(p.carrier, Axis::Torsion)
                    .ok_or_else(|| AssembleError::NotYet {
                        what: format!("planetary set `{}` without a carrier rotation", p.name),
                    })
            })
            .collect::<Result<Vec<usize>, AssembleError>>()?;
        let fit = fit::Fit::new(model, set, vary, coordinates.len());
        let mut carriers = Carriers {
            model: model.clone(),
            set,
            vary: vary.to_vec(),
            coordinates,
            fit,
            rows: Default::default(),
            cache: RefCell::new(None),
        };
        let part = carriers.at(&vec![0.0; dofs.len()]);
        let rows = (0..carriers.coordinates.len())
            .map(|s| rate_rows(&part, s))
            .collect();
        carriers.rows = std::rc::Rc::new(rows);
        Ok(Some(carriers))
    }

    /// The turning part at the carrier angles of the coordinates `q`.
    pub fn at(&self, q: &[f64]) -> std::rc::Rc<System> {
        let angles: Vec<f64> = self.coordinates.iter().map(|&c| q[c]).collect();
        let mut cache = self.cache.borrow_mut();
        if let Some((a, sys)) = &*cache {
            if *a == angles {
                return sys.clone();
            }
        }
        let sys = match &self.fit {
            // The previous angles' matrices are rewritten in place when nothing else holds
            // them (the Newton matrix keeps those of its factorization).
            Some(fit) => {
                let mut old = cache.take().map(|(_, sys)| sys);
                match old.as_mut().and_then(std::rc::Rc::get_mut) {
                    Some(sys) => {
                        fit.update(&angles, &self.vary, sys);
                        old.expect("just rewritten")
                    }
                    None => std::rc::Rc::new(fit.at(&angles, &self.vary)),
                }
            }
            None => {
                let scope = turning_scope(&self.vary);
                std::rc::Rc::new(
                    assemble::assemble_scoped(&self.model, self.set, &angles, scope)
                        .expect("assembled once at construction, with the same model"),
                )
            }
        };
        *cache = Some((angles, sys.clone()));
        sys
    }

    /// The design derivatives of sensitivity `k`'s variable, in the order of `vary`.
    pub fn design(&self, k: usize) -> DesignId {
        self.vary[k]
    }
}

/// What the turning part's assemblies compute: the planetary sets alone, zeros kept (so the
/// pattern does not change with the angle), the derivatives of the sensitivities' designs.
fn turning_scope(vary: &[DesignId]) -> Scope<'_> {
    Scope {
        which: Which::OnlyPlanetary,
        keep_zeros: true,
        vary: Some(vary),
    }
}

/// `y += f A x` over unsummed triplets.
pub fn mul_add(e: &Entries, f: f64, x: &[f64], y: &mut [f64]) {
    for &(i, j, v) in &e.0 {
        y[i] += f * v * x[j];
    }
}

/// The rows of each set's rates: where the Jacobian's carrier column has entries.
pub fn rate_rows(sys: &System, set: usize) -> Vec<usize> {
    let mut rows: Vec<usize> = [
        &sys.dk_dcarrier[set],
        &sys.dm_dcarrier[set],
        &sys.dc_dcarrier[set],
    ]
    .iter()
    .flat_map(|e| e.0.iter().map(|&(i, _, _)| i))
    .collect();
    rows.sort_unstable();
    rows.dedup();
    rows
}

/// The carrier column of the Newton matrix's coordinate block for set `s`:
/// `c (dK/dphi q + dC/dphi v) + dM/dphi z_v`, dense over the coordinates.
pub fn column(sys: &System, s: usize, c: f64, q: &[f64], v: &[f64], zv: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; q.len()];
    mul_add(&sys.dk_dcarrier[s], c, q, &mut g);
    mul_add(&sys.dc_dcarrier[s], c, v, &mut g);
    mul_add(&sys.dm_dcarrier[s], 1.0, zv, &mut g);
    g
}
