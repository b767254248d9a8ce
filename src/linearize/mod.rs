//! Electromechanical modes: the eigenvalues of motor plus mechanics, linearized at the steady
//! operating point (docs/model.md section 8). The electrical modes, the electromechanical mode
//! and the torsional modes with the motor's electromagnetic stiffness and damping, each with
//! its frequency, damping ratio and electrical participation, paired with the mechanics-only
//! modes of [`crate::modal`] and with the same mechanics' damped modes without the motor's
//! coupling, and the eigenvalue sensitivities to every design variable.
//!
//! Layers: this module reads the transient's problem (`simulate`), the mechanical modes
//! (`modal`) and the assembly; nothing below imports it.

mod eigen;
mod error;
mod pairing;
mod point;
mod rates;

pub use error::{LinearError, LinearWarning, MAX_STATES};
pub use point::Coupling;

use crate::modal::{self, ModeSet};
use crate::model::{DesignId, DofSet, Model};
use faer::c64;
use point::Point;

/// What a coupled mode mostly is, by its electrical participation `e`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// `e >= 0.9`: the circuits' own transients (the stator and rotor fluxes).
    Electrical,
    /// `0.1 < e < 0.9`.
    Electromechanical,
    /// `e <= 0.1`: a torsional (or lateral) mode, shifted and damped by the motor.
    Mechanical,
    /// The zero eigenvalue of the drive's angle: turning it as a whole changes nothing.
    Rotation,
}

/// Electrical participation above which a mode is electrical, below `1 -` which mechanical.
const ELECTRICAL: f64 = 0.9;

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Electrical => "electrical",
            Kind::Electromechanical => "electromech.",
            Kind::Mechanical => "mechanical",
            Kind::Rotation => "rotation",
        }
    }
}

/// A damped mode: frequency and damping ratio of an eigenvalue `lambda = -zeta w + i w_d`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damped {
    /// Damped frequency `Im lambda / 2 pi`, Hz (0 for a real eigenvalue).
    pub frequency: f64,
    /// Undamped natural frequency `|lambda| / 2 pi`, Hz.
    pub natural: f64,
    /// `-Re lambda / |lambda|` (1 for a real decaying eigenvalue, 0 for the rotation).
    pub damping_ratio: f64,
}

impl Damped {
    pub fn of(l: c64) -> Damped {
        let tau = 2.0 * std::f64::consts::PI;
        let m = l.re.hypot(l.im);
        Damped {
            frequency: l.im.abs() / tau,
            natural: m / tau,
            damping_ratio: if m > 0.0 { -l.re / m } else { 0.0 },
        }
    }
}

#[derive(Clone, Debug)]
pub struct CoupledMode {
    /// The eigenvalue (1/s), the one of a complex pair with `Im >= 0`.
    pub lambda: c64,
    pub damped: Damped,
    /// Share of the participation factors on the currents (the rest on the mechanics).
    pub electrical: f64,
    pub kind: Kind,
    /// The mechanics-only mode (index into [`CoupledModes::uncoupled`]) it continues, and the
    /// mass-weighted correlation of their shapes (1: the same shape).
    pub uncoupled: Option<(usize, f64)>,
    /// The same mechanics with its dampers and loads but without the motor's coupling.
    pub without_motor: Option<Damped>,
    /// `d lambda / d b` for every design variable (empty with [`LinearWarning`]).
    pub sensitivities: Vec<(DesignId, c64)>,
}

/// A motor at the operating point.
#[derive(Clone, Debug, PartialEq)]
pub struct Operating {
    pub motor: String,
    /// Rotor speed and its supply's synchronous speed, rad/s.
    pub speed: f64,
    pub synchronous: f64,
    /// Air-gap torque, N*m.
    pub torque: f64,
}

pub struct CoupledModes {
    pub set: DofSet,
    /// Currents plus twice the mechanical coordinates.
    pub states: usize,
    pub currents: usize,
    pub operating: Vec<Operating>,
    /// By undamped natural frequency.
    pub modes: Vec<CoupledMode>,
    pub uncoupled: ModeSet,
    pub warnings: Vec<LinearWarning>,
}

/// Every eigenvalue of the drive linearized at its operating point (for tests and studies).
pub fn eigenvalues(model: &Model, set: DofSet, c: Coupling) -> Result<Vec<c64>, LinearError> {
    let mut p = point::operating_point(model, set)?;
    let len = checked_len(&p)?;
    let (j, b) = point::linearized(&mut p, c);
    Ok(eigen::solve(len, &j, &b, eigen::Left::Not)?.values)
}

/// `J` and `B` at the operating point with their total rates `(dJ/db, dB/db)` to every design
/// variable, dense and row-major: what the sensitivities are formed from (for tests).
pub struct Linearized {
    pub states: usize,
    pub j: Vec<f64>,
    pub b: Vec<f64>,
    pub rates: Vec<(Vec<f64>, Vec<f64>)>,
}

/// The linearization of `model` in `set` at its operating point, with every rate.
pub fn linearized(model: &Model, set: DofSet) -> Result<Linearized, LinearError> {
    let mut p = point::operating_point(model, set)?;
    let len = checked_len(&p)?;
    let (j, b) = point::linearized(&mut p, Coupling::Full);
    let dense = |e: &rates::Entries| {
        let mut m = vec![0.0; len * len];
        for &(r, c, v) in e {
            m[r * len + c] += v;
        }
        m
    };
    let rates = (0..model.designs.len())
        .map(|d| {
            let (dj, db) = rates::rates(&p, DesignId(d));
            (dense(&dj), dense(&db))
        })
        .collect();
    Ok(Linearized {
        states: len,
        j,
        b,
        rates,
    })
}

fn checked_len(p: &Point) -> Result<usize, LinearError> {
    let len = p.states();
    if len > MAX_STATES {
        return Err(LinearError::TooLarge { states: len });
    }
    Ok(len)
}

/// The electromechanical modes of `model` in `set`, beside its lowest `count` mechanical
/// modes: every mode that is not mechanical, and the coupled continuation of each of those.
pub fn coupled_modes(
    model: &Model,
    set: DofSet,
    count: usize,
) -> Result<CoupledModes, LinearError> {
    let mut p = point::operating_point(model, set)?;
    let len = checked_len(&p)?;
    let uncoupled = modal::solve(&p.sys, count)?;
    let (j, b) = point::linearized(&mut p, Coupling::Full);
    let full = eigen::solve(len, &j, &b, eigen::Left::Wanted)?;
    let (jr, br) = point::linearized(&mut p, Coupling::Removed);
    let removed = eigen::solve(len, &jr, &br, eigen::Left::Not)?;
    let mut modes = pairing::modes(&p, &full, &uncoupled);
    pairing::without_motor(&p, &removed, &uncoupled, &mut modes);
    let mut warnings = Vec::new();
    if p.cs.carriers_coordinates().is_some() {
        warnings.push(LinearWarning::NoSensitivities { set: set.name() });
    } else {
        sensitivities(&p, &full, &mut modes);
    }
    Ok(CoupledModes {
        set,
        states: len,
        currents: p.cs.ne,
        operating: operating(&p),
        modes,
        uncoupled,
        warnings,
    })
}

/// `d lambda_i / db = u_i (dJ/db - lambda_i dB/db) v_i` with `u_i B v_i = 1`.
fn sensitivities(p: &Point, e: &eigen::Eigen, modes: &mut [CoupledMode]) {
    let designs = p.sys.dk.len();
    let rates: Vec<_> = (0..designs).map(|d| rates::rates(p, DesignId(d))).collect();
    for m in modes.iter_mut() {
        let i = pairing::index_of(e, m.lambda);
        let l = e.values[i];
        m.sensitivities = rates
            .iter()
            .enumerate()
            .map(|(d, (dj, db))| {
                let mut s = c64::new(0.0, 0.0);
                for &(r, c, v) in dj {
                    s += e.pencil_left[(i, r)] * e.right[(c, i)] * v;
                }
                for &(r, c, v) in db {
                    s -= l * e.pencil_left[(i, r)] * e.right[(c, i)] * v;
                }
                (DesignId(d), s)
            })
            .collect();
    }
}

fn operating(p: &Point) -> Vec<Operating> {
    let x = p.x();
    let iv = p.cs.ne + p.cs.n;
    let torques = p.cs.torques(x);
    p.cs.motors
        .iter()
        .zip(torques)
        .map(|(mp, torque)| Operating {
            motor: mp.name.clone(),
            speed: x[iv + mp.rotor],
            synchronous: mp.frame_speed(p.t) / mp.mx.pole_pairs,
            torque,
        })
        .collect()
}
