//! The DOL start of the peers' chain (issue 4): simulation alone and with P forward
//! sensitivities, N = 8, 64, 512, over 0 .. 2 s at rtol 1e-6, output every 1 ms. The
//! parameters are the peers' first P of Lm, Rr, k_s, Ls, Rs, J0, k_z, beta, Rp, Lp. Run with
//! `cargo bench --bench simulate`; compare with `python3 cvodes_peer.py` in the peers' folder.

use drivec::model::blocks;
use drivec::model::{DesignId, Model, Simulate};
use drivec::simulate::{simulate, Sensitivities, Settings};

fn main() {
    divan::main();
}

const ORDER: [&str; 10] = [
    "Lm", "Rr", "k_s", "Ls", "Rs", "J0", "k_z", "beta", "Rp", "Lp",
];

/// The model of `text`, which must check clean, and its `simulate` block `name`.
fn model_and_block(text: String, name: &str) -> (Model, Simulate) {
    let mut db = drivec::source::SourceDb::new();
    let id = db.add("bench.drive", text);
    let m = drivec::elab::check(&mut db, id, &Default::default())
        .model
        .expect("the drive checks clean");
    let sim = blocks::find::<Simulate>(&m, Some(name))
        .cloned()
        .expect("the simulate block");
    (m, sim)
}

fn setup(n: usize, p: usize) -> (Model, Simulate, Settings) {
    let (m, sim) = model_and_block(drivec::generate::chain(n), "startup");
    let ids = ORDER[..p]
        .iter()
        .map(|name| DesignId(m.designs.iter().position(|d| d.name == *name).unwrap()))
        .collect();
    let settings = Settings {
        sensitivities: Sensitivities::To(ids),
        ..Settings::default()
    };
    (m, sim, settings)
}

#[divan::bench(args = [(8, 0), (8, 3), (8, 10), (64, 0), (64, 3), (64, 10), (512, 0), (512, 3), (512, 10)], sample_count = 3, sample_size = 1)]
fn dol_start(bencher: divan::Bencher, (n, p): (usize, usize)) {
    let (m, sim, settings) = setup(n, p);
    bencher.bench(|| {
        let run = simulate(&m, &sim, &settings).expect("simulates");
        divan::black_box(run.stats.steps)
    });
}

/// The shipped paper study (a planetary stage among parallel-axis stages): its `startup`
/// simulation in the torsional set and, with the same drive, in the planar set, where the
/// planetary matrices turn with the carrier; with and without the block's three
/// sensitivities.
#[divan::bench(args = [("torsional", false), ("torsional", true), ("planar", false), ("planar", true)], sample_count = 3, sample_size = 1)]
fn paper_study(bencher: divan::Bencher, (dofs, sens): (&str, bool)) {
    let text = include_str!("../examples/paper_study.drive").replace(
        "grid = 1 ms\n    dofs = torsional",
        &format!("grid = 1 ms\n    dofs = {dofs}"),
    );
    let (m, sim) = model_and_block(text, "startup");
    assert_eq!(format!("{:?}", sim.dofs).to_lowercase(), dofs);
    let settings = Settings {
        sensitivities: if sens {
            Sensitivities::OfAnalysis
        } else {
            Sensitivities::Off
        },
        ..Settings::default()
    };
    bencher.bench(|| {
        let run = simulate(&m, &sim, &settings).expect("simulates");
        divan::black_box(run.stats.steps)
    });
}
