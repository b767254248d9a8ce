//! `drivec matrices FILE --out DIR`: M, C, K, the motors' L* and R, and every derivative as
//! Matrix Market files, with the DOF map as CSV.

use super::{checked_model, failure, io, Output, Stop};
use super::{Color, Dofs};
use drivec::assemble::motor::{motor_matrices, MotorMatrices};
use drivec::assemble::{Entries, System};
use drivec::model::{DofSet, Model};
use drivec::report::matrices as mm;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    pub file: PathBuf,
    /// The directory to write into (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// DOF set (default: the drive's).
    #[arg(long, value_enum)]
    pub dofs: Option<Dofs>,
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    pub color: Color,
}

pub fn run(args: &Args, out: Output) -> Result<(), Stop> {
    let checked = checked_model(&args.file, None, args.dofs.map(Dofs::set), out)?;
    let model = &checked.model;
    let set = args.dofs.map(Dofs::set).unwrap_or(model.dofs);
    let sys = drivec::assemble::assemble(model, set).map_err(|e| {
        failure::report(
            out,
            "assembly",
            e.code(),
            &e.to_string(),
            "this part of the model cannot be assembled by this version; leave it out to get the matrices of the rest",
        )
    })?;
    let motors: Vec<MotorMatrices> = model
        .motors
        .iter()
        .map(|m| motor_matrices(m, model.designs.len()))
        .collect();
    let files = plan(model, set, &sys, &motors, &args.out);
    let count = files.len();
    io::write_set(&checked.inputs(), files)?;
    io::print(|w| {
        writeln!(
            w,
            "{}: wrote {count} files to {} ({} coordinates)",
            super::shown(&args.file),
            super::shown(&args.out),
            sys.len()
        )
    })
}

/// Every file with its writer: the derivatives that are zero everywhere are left out.
fn plan<'a>(
    model: &'a Model,
    set: DofSet,
    sys: &'a System,
    motors: &'a [MotorMatrices],
    dir: &Path,
) -> Vec<(PathBuf, io::Writer<'a>)> {
    let n = sys.len();
    let what = move |m: &str| {
        format!(
            "{m} of drive `{}`, {} DOF set, SI units; rows and columns as in dofs.csv",
            model.name,
            set.name()
        )
    };
    let sparse = move |e: &'a Entries, comment: String| -> io::Writer<'a> {
        Box::new(move |w: &mut dyn Write| mm::matrix_market(n, e, &comment, w))
    };
    let mut files: Vec<(PathBuf, io::Writer<'a>)> = vec![(
        dir.join("dofs.csv"),
        Box::new(move |w: &mut dyn Write| mm::dof_csv(model, &sys.dofs, w)),
    )];
    for (name, e, title) in [
        ("M", &sys.m, "mass matrix M"),
        ("K", &sys.k, "stiffness matrix K"),
        ("C", &sys.c, "damping matrix C"),
    ] {
        files.push((dir.join(format!("{name}.mtx")), sparse(e, what(title))));
    }
    let zero = |e: &Entries| e.0.iter().all(|(_, _, v)| *v == 0.0);
    for (d, dv) in model.designs.iter().enumerate() {
        for (m, e) in [("M", &sys.dm[d]), ("K", &sys.dk[d]), ("C", &sys.dc[d])] {
            if !zero(e) {
                let comment = what(&format!("d{m}/d{} (per {})", dv.name, dv.unit));
                files.push((
                    dir.join(format!("d{m}_d{}.mtx", dv.name)),
                    sparse(e, comment),
                ));
            }
        }
    }
    for (si, ps) in model.planetaries.iter().enumerate() {
        let mut rates = vec![
            (
                format!("K_dcarrier_{}", ps.name),
                "K",
                None,
                &sys.dk_dcarrier[si],
            ),
            (
                format!("M_dcarrier_{}", ps.name),
                "M",
                None,
                &sys.dm_dcarrier[si],
            ),
        ];
        for (d, dv) in model.designs.iter().enumerate() {
            rates.push((
                format!("K_dcarrier_{}_d{}", ps.name, dv.name),
                "K",
                Some(dv),
                &sys.dk_dcarrier_db[si][d],
            ));
            rates.push((
                format!("M_dcarrier_{}_d{}", ps.name, dv.name),
                "M",
                Some(dv),
                &sys.dm_dcarrier_db[si][d],
            ));
        }
        for (file, m, dv, e) in rates {
            if zero(e) {
                continue;
            }
            let of = dv.map_or(String::new(), |dv| {
                format!("d/d{} (per {}) of ", dv.name, dv.unit)
            });
            let comment = what(&format!(
                "{of}d{m}/d(carrier angle of `{}`) (per rad)",
                ps.name
            ));
            files.push((dir.join(format!("d{file}.mtx")), sparse(e, comment)));
        }
    }
    for (m, mx) in model.motors.iter().zip(motors) {
        let dense = |x: &'a Vec<Vec<f64>>, comment: String| -> io::Writer<'a> {
            Box::new(move |w: &mut dyn Write| mm::matrix_market_dense(x, &comment, w))
        };
        let currents = if mx.n == 6 { ", i_px, i_py" } else { "" };
        files.push((
            dir.join(format!("{}_L.mtx", m.name)),
            dense(
                &mx.l,
                format!(
                    "L* of motor `{}`, currents [i_sx, i_sy, i_rx, i_ry{currents}], SI units",
                    m.name
                ),
            ),
        ));
        files.push((
            dir.join(format!("{}_R.mtx", m.name)),
            dense(
                &mx.r,
                format!(
                    "R of motor `{}` (R* = R + Omega L*, Omega from the speeds)",
                    m.name
                ),
            ),
        ));
        for (d, dv) in model.designs.iter().enumerate() {
            let all_zero = mx.dl[d]
                .iter()
                .flatten()
                .chain(mx.dr[d].iter().flatten())
                .all(|v| *v == 0.0);
            if all_zero {
                continue;
            }
            files.push((
                dir.join(format!("{}_dL_d{}.mtx", m.name, dv.name)),
                dense(&mx.dl[d], format!("dL*/d{} of motor `{}`", dv.name, m.name)),
            ));
            files.push((
                dir.join(format!("{}_dR_d{}.mtx", m.name, dv.name)),
                dense(&mx.dr[d], format!("dR/d{} of motor `{}`", dv.name, m.name)),
            ));
        }
    }
    files
}
