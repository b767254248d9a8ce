//! The turning matrices as trigonometric polynomials of the carrier angles. A planet's
//! position angle turns the directions of its meshes and bearing, and each matrix entry is a
//! quadratic form in those directions: `a + b1 cos phi + c1 sin phi + b2 cos 2 phi +
//! c2 sin 2 phi` per set. Five assemblies per set at equally spaced angles give the
//! coefficients exactly (a discrete Fourier transform), and two more at other angles confirm
//! the form; an evaluation is then a few multiply-adds per entry instead of an assembly with
//! dual numbers. When the confirmation fails, the caller assembles at every angle.

use crate::assemble::{self, Entries, System};
use crate::model::*;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The sample angles: five, equally spaced, the first zero.
fn samples() -> [f64; 5] {
    std::array::from_fn(|j| 2.0 * PI * j as f64 / 5.0)
}

/// The basis beyond the constant and its derivative at `phi`.
fn basis(phi: f64) -> ([f64; 4], [f64; 4]) {
    let (s1, c1) = phi.sin_cos();
    let (s2, c2) = (2.0 * phi).sin_cos();
    ([c1, s1, c2, s2], [-s1, c1, -2.0 * s2, 2.0 * c2])
}

pub struct Fit {
    /// The matrices at all carrier angles zero; its rates and their design derivatives,
    /// which the simulation does not use, are left empty.
    base: System,
    /// Per slot (see [`slots`]): the entries that turn with any carrier, the only ones an
    /// update rewrites.
    moving: Vec<Vec<usize>>,
    /// Per slot: the four coefficients of each moving entry, taken against the value at angle
    /// zero (`cos - 1` for the cosines), entry by entry, each entry's sets side by side (the
    /// update's loop reads them in order).
    moving_coefficients: Vec<Vec<[f64; 4]>>,
    /// Per set and per matrix (M, K, C: the first three slots): the positions among the
    /// moving entries of those that turn with that set's carrier, the entries of its rates.
    turning: Vec<[Vec<usize>; 3]>,
}

/// The matrices the simulation reads, in a fixed order: M, K, C, then dM, dK, dC of each
/// sensitivity's design variable.
fn slots<'a>(sys: &'a System, vary: &[DesignId]) -> Vec<&'a Entries> {
    let mut out = vec![&sys.m, &sys.k, &sys.c];
    for d in vary {
        out.extend([&sys.dm[d.0], &sys.dk[d.0], &sys.dc[d.0]]);
    }
    out
}

fn slots_mut<'a>(sys: &'a mut System, vary: &[DesignId]) -> Vec<&'a mut Entries> {
    let System {
        m,
        k,
        c,
        dm,
        dk,
        dc,
        ..
    } = sys;
    let mut out = vec![m, k, c];
    // Distinct design variables ([`Fit::new`] refuses repeats), so each is taken once.
    let mut derivatives: Vec<_> = (dm.iter_mut().zip(dk.iter_mut()).zip(dc.iter_mut()))
        .map(Some)
        .collect();
    for d in vary {
        if let Some(((dm, dk), dc)) = derivatives[d.0].take() {
            out.extend([dm, dk, dc]);
        }
    }
    out
}

/// Whether two slots list the same entries in the same order.
fn aligned(a: &Entries, b: &Entries) -> bool {
    a.0.len() == b.0.len() && a.0.iter().zip(&b.0).all(|(x, y)| (x.0, x.1) == (y.0, y.1))
}

/// Duplicates summed, for comparing unsummed triplets.
fn summed(e: &Entries) -> BTreeMap<(usize, usize), f64> {
    let mut m = BTreeMap::new();
    for &(i, j, v) in &e.0 {
        *m.entry((i, j)).or_insert(0.0) += v;
    }
    m
}

/// Whether `a` and `b` agree entry by entry to `tol`.
fn agree(a: &Entries, b: &Entries, tol: f64) -> bool {
    let (a, b) = (summed(a), summed(b));
    let close = |x: &BTreeMap<(usize, usize), f64>, y: &BTreeMap<(usize, usize), f64>| {
        x.iter()
            .all(|(k, v)| (v - y.get(k).unwrap_or(&0.0)).abs() <= tol)
    };
    close(&a, &b) && close(&b, &a)
}

impl Fit {
    /// The fit of the planetary part of `model` in `set`, or `None` when the assemblies do
    /// not keep one pattern or the form is not confirmed.
    pub fn new(model: &Model, set: DofSet, vary: &[DesignId], sets: usize) -> Option<Fit> {
        let scope = super::turning_scope(vary);
        let at = |angles: &[f64]| assemble::assemble_scoped(model, set, angles, scope).ok();
        let mut distinct = vary.to_vec();
        distinct.sort_by_key(|d| d.0);
        distinct.dedup();
        if distinct.len() != vary.len() {
            return None;
        }
        let mut base = at(&vec![0.0; sets])?;
        let samples = (0..sets)
            .map(|s| {
                set_samples(&base, vary, |phi| {
                    let mut angles = vec![0.0; sets];
                    angles[s] = phi;
                    at(&angles)
                })
            })
            .collect::<Option<Vec<_>>>()?;
        // Each slot's largest entry at any sample: the scale of its round-off.
        let size: Vec<f64> = (0..slots(&base, vary).len())
            .map(|k| {
                let values = samples.iter().flat_map(|set| set[k].iter().flatten());
                values.fold(0.0f64, |m, v| m.max(v.abs()))
            })
            .collect();
        // Per set, slot and entry: the four coefficients.
        let coefficients: Vec<Vec<Vec<[f64; 4]>>> = samples
            .iter()
            .map(|values| {
                let fit = |(slot, &size): (&Vec<Vec<f64>>, &f64)| -> Vec<[f64; 4]> {
                    slot.iter().map(|v| transform(v, size)).collect()
                };
                values.iter().zip(&size).map(fit).collect()
            })
            .collect();
        let (mut moving, mut moving_coefficients) = (Vec::new(), Vec::new());
        for (k, slot) in slots(&base, vary).iter().enumerate() {
            let turns = |e: &usize| coefficients.iter().any(|c| c[k][*e] != [0.0; 4]);
            let entries: Vec<usize> = (0..slot.0.len()).filter(turns).collect();
            let of_entry = |&e: &usize| coefficients.iter().map(move |c| c[k][e]);
            moving_coefficients.push(entries.iter().flat_map(of_entry).collect::<Vec<_>>());
            moving.push(entries);
        }
        let turning = (0..sets)
            .map(|s| {
                std::array::from_fn(|k| {
                    let turns = |p: &usize| moving_coefficients[k][p * sets + s] != [0.0; 4];
                    (0..moving[k].len()).filter(turns).collect()
                })
            })
            .collect();
        base.dk_dcarrier.clear();
        base.dm_dcarrier.clear();
        base.dc_dcarrier.clear();
        base.dk_dcarrier_db.clear();
        base.dm_dcarrier_db.clear();
        base.stiffness_parts.clear();
        let fit = Fit {
            base,
            moving,
            moving_coefficients,
            turning,
        };
        // Confirmed at angles that are none of the samples, each set at its own.
        for trial in [[0.37, 1.9], [-2.3, 0.81]] {
            let angles: Vec<f64> = (0..sets).map(|s| trial[0] + trial[1] * s as f64).collect();
            if !fit.matches(&at(&angles)?, &angles, vary, &size) {
                return None;
            }
        }
        Some(fit)
    }

    /// Whether the fit at `angles` agrees with the assembly `exact` there, values and rates,
    /// to 1e-11 of each slot's largest sampled entry `size`.
    fn matches(&self, exact: &System, angles: &[f64], vary: &[DesignId], size: &[f64]) -> bool {
        let fitted = self.at(angles, vary);
        let (f, e) = (slots(&fitted, vary), slots(exact, vary));
        let values = (f.iter().zip(&e).zip(size)).all(|((f, e), &size)| agree(f, e, 1e-11 * size));
        let rates = (0..angles.len()).all(|s| {
            [
                (&fitted.dm_dcarrier[s], &exact.dm_dcarrier[s], size[0]),
                (&fitted.dk_dcarrier[s], &exact.dk_dcarrier[s], size[1]),
                (&fitted.dc_dcarrier[s], &exact.dc_dcarrier[s], size[2]),
            ]
            .iter()
            .all(|(f, e, size)| agree(f, e, 1e-11 * size))
        });
        values && rates
    }

    /// The matrices and their carrier rates at `angles` (one per set).
    pub fn at(&self, angles: &[f64], vary: &[DesignId]) -> System {
        let mut sys = self.base.clone();
        for turning in &self.turning {
            let rates = |k: usize, base: &Entries| {
                let entry = |&p: &usize| {
                    let (i, j, _) = base.0[self.moving[k][p]];
                    (i, j, 0.0)
                };
                Entries(turning[k].iter().map(entry).collect())
            };
            sys.dm_dcarrier.push(rates(0, &self.base.m));
            sys.dk_dcarrier.push(rates(1, &self.base.k));
            sys.dc_dcarrier.push(rates(2, &self.base.c));
        }
        self.update(angles, vary, &mut sys);
        sys
    }

    /// Overwrites the values and rates of `sys`, made by [`Fit::at`] for the same `vary`,
    /// with those at `angles`: no allocation, and the entries that do not turn keep the
    /// values `at` gave them.
    pub fn update(&self, angles: &[f64], vary: &[DesignId], sys: &mut System) {
        let turns: Vec<([f64; 4], [f64; 4])> = angles.iter().map(|&p| basis(p)).collect();
        // Against the values at angle zero: `cos - 1` for the cosines.
        let terms: Vec<[f64; 4]> = turns
            .iter()
            .map(|(b, _)| [b[0] - 1.0, b[1], b[2] - 1.0, b[3]])
            .collect();
        let base = slots(&self.base, vary);
        for (k, (slot, base)) in slots_mut(sys, vary).into_iter().zip(base).enumerate() {
            let coefficients = self.moving_coefficients[k].chunks_exact(terms.len());
            for (&e, cs) in self.moving[k].iter().zip(coefficients) {
                let mut v = base.0[e].2;
                for (c, t) in cs.iter().zip(&terms) {
                    v += c[0] * t[0] + c[1] * t[1] + c[2] * t[2] + c[3] * t[3];
                }
                slot.0[e].2 = v;
            }
        }
        let sets = turns.len();
        for (s, (_, db)) in turns.iter().enumerate() {
            let rates = [
                &mut sys.dm_dcarrier[s],
                &mut sys.dk_dcarrier[s],
                &mut sys.dc_dcarrier[s],
            ];
            for (k, rate) in rates.into_iter().enumerate() {
                for (x, &p) in rate.0.iter_mut().zip(&self.turning[s][k]) {
                    let c = &self.moving_coefficients[k][p * sets + s];
                    x.2 = c[0] * db[0] + c[1] * db[1] + c[2] * db[2] + c[3] * db[3];
                }
            }
        }
    }
}

/// One set's values at the sample angles, per slot and entry, from `base` (all angles zero)
/// and the assemblies `at(phi)` with that set's carrier at the other sample angles; `None`
/// when an assembly fails or changes the pattern.
fn set_samples(
    base: &System,
    vary: &[DesignId],
    at: impl Fn(f64) -> Option<System>,
) -> Option<Vec<Vec<Vec<f64>>>> {
    let mut values: Vec<Vec<Vec<f64>>> = slots(base, vary)
        .iter()
        .map(|e| e.0.iter().map(|x| vec![x.2]).collect())
        .collect();
    for &phi in &samples()[1..] {
        let sys = at(phi)?;
        for ((v, a), b) in values
            .iter_mut()
            .zip(slots(base, vary))
            .zip(slots(&sys, vary))
        {
            if !aligned(a, b) {
                return None;
            }
            for (v, x) in v.iter_mut().zip(&b.0) {
                v.push(x.2);
            }
        }
    }
    Some(values)
}

/// The coefficients of `cos - 1, sin, cos 2 - 1, sin 2` from the values at the sample angles
/// (the first at zero), with those below the round-off of a slot of largest entry `size` set
/// to zero: an entry that does not turn keeps its value exactly.
fn transform(v: &[f64], size: f64) -> [f64; 4] {
    let mut c = [0.0; 4];
    for (x, phi) in v.iter().zip(samples()) {
        let (b, _) = basis(phi);
        for (c, b) in c.iter_mut().zip(b) {
            *c += 0.4 * x * b;
        }
    }
    c.map(|c| if c.abs() <= 1e-13 * size { 0.0 } else { c })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest entry of a slot in size.
    fn largest(e: &Entries) -> f64 {
        e.0.iter().fold(0.0f64, |m, x| m.max(x.2.abs()))
    }

    /// Every slot and rate of `sys`, summed.
    fn summed_all(sys: &System, vary: &[DesignId]) -> Vec<BTreeMap<(usize, usize), f64>> {
        let rates = sys
            .dm_dcarrier
            .iter()
            .chain(&sys.dk_dcarrier)
            .chain(&sys.dc_dcarrier);
        slots(sys, vary)
            .into_iter()
            .chain(rates)
            .map(summed)
            .collect()
    }

    fn model(text: &str) -> Model {
        let mut db = crate::source::SourceDb::new();
        let id = db.add("fit.drive", text.to_string());
        let checked = crate::elab::check(&mut db, id, &crate::elab::Options::default());
        checked.model.expect("the test drive checks")
    }

    /// Two planetary sets in series (damped meshes, Rayleigh damping), every design variable a
    /// sensitivity: the fit, evaluated at angles of neither its samples nor its confirmation,
    /// against assemblies there, values, design derivatives and rates.
    #[test]
    fn fitted_matrices_match_assemblies_at_turned_angles() {
        let set = |name: &str, sun: &str, carrier: &str| {
            format!(
                "    planetary {name} {{
        sun on {sun} {{ teeth = 24 }}
        ring fixed {{ teeth = 84 }}
        planets 3 {{ teeth = 30, mass = mp, inertia = 0.08 kg*m^2, inertia_tilt = 0.05 kg*m^2, bearing = kb }}
        carrier on {carrier}
        module = 6 mm, pressure_angle = 20 deg, mesh_stiffness = ks, mesh_damping = 2e4 N*s/m
    }}
"
            )
        };
        let body = |name: &str| {
            format!(
                "    rigid {name} {{ inertia = 0.5 kg*m^2, mass = 20 kg, inertia_y = 0.3 kg*m^2, inertia_z = 0.3 kg*m^2 }}
    bearing b_{name} on {name} {{ radial = 8e8 N/m, axial = 1e9 N/m, tilt = 1e7 N*m/rad }}
"
            )
        };
        let text = format!(
            "design ks = 1e9 N/m in 1e8 N/m .. 1e10 N/m
design kb = 1e9 N/m in 1e8 N/m .. 1e10 N/m
design mp = 5 kg in 1 kg .. 20 kg
drive d {{
{}{}{}{}    spring link: c1 -- s2 {{ torsion = 1e6 N*m/rad }}
{}{}    damping rayleigh {{ alpha = 0.5 1/s, beta = 1e-5 s }}
}}",
            body("s1"),
            body("c1"),
            body("s2"),
            body("c2"),
            set("p1", "s1", "c1"),
            set("p2", "s2", "c2"),
        );
        let m = model(&text);
        let vary: Vec<DesignId> = (0..3).map(DesignId).collect();
        for dofs in [DofSet::Planar, DofSet::Spatial] {
            let fit = Fit::new(&m, dofs, &vary, 2).expect("the form holds");
            let scope = super::super::turning_scope(&vary);
            // Rewritten in place from angle to angle, as the simulation does.
            let mut reused = fit.at(&[0.0, 0.0], &vary);
            for angles in [[0.9, -1.3], [2.2, 3.0], [-0.4, 0.05]] {
                let exact = assemble::assemble_scoped(&m, dofs, &angles, scope).unwrap();
                let fitted = fit.at(&angles, &vary);
                fit.update(&angles, &vary, &mut reused);
                assert_eq!(summed_all(&fitted, &vary), summed_all(&reused, &vary));
                let (e, f) = (slots(&exact, &vary), slots(&fitted, &vary));
                assert_eq!(e.len(), 12);
                for (k, (e, f)) in e.iter().zip(&f).enumerate() {
                    let size = largest(e);
                    assert!(
                        agree(e, f, 1e-11 * size),
                        "{dofs:?}: slot {k} at {angles:?}"
                    );
                }
                // M, K, C and the derivatives that exist: dK/dks, dC/dks (Rayleigh), dK/dkb,
                // dC/dkb, dM/dmp, dC/dmp.
                let filled = e.iter().filter(|e| largest(e) > 0.0).count();
                assert_eq!(filled, 9, "{dofs:?}");
                for s in 0..2 {
                    for (name, e, f, size) in [
                        (
                            "M",
                            &exact.dm_dcarrier[s],
                            &fitted.dm_dcarrier[s],
                            largest(&exact.m),
                        ),
                        (
                            "K",
                            &exact.dk_dcarrier[s],
                            &fitted.dk_dcarrier[s],
                            largest(&exact.k),
                        ),
                        (
                            "C",
                            &exact.dc_dcarrier[s],
                            &fitted.dc_dcarrier[s],
                            largest(&exact.c),
                        ),
                    ] {
                        assert!(
                            largest(f) > 1e-6 * size,
                            "{dofs:?}: d{name}/dphi_{s} is zero"
                        );
                        assert!(agree(e, f, 1e-11 * size), "{dofs:?}: d{name}/dphi_{s}");
                    }
                }
            }
        }
    }
}
