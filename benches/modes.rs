//! Assembly plus the lowest 20 modes of a 10,000-coordinate model (issue 3): the peers'
//! chain with N = 9996 segments, torsional. Run with `cargo bench --bench modes`; peak memory
//! with `/usr/bin/time -v target/release/drivec modes --count 20 FILE`.

use drivec::model::DofSet;

fn main() {
    divan::main();
}

fn model(n: usize) -> drivec::model::Model {
    let mut db = drivec::source::SourceDb::new();
    let id = db.add("chain.drive", drivec::generate::chain(n));
    drivec::elab::check(&mut db, id, &Default::default())
        .model
        .expect("the generated chain checks clean")
}

#[divan::bench(args = [996, 9996], sample_count = 10)]
fn assemble_and_20_modes(bencher: divan::Bencher, n: usize) {
    let m = model(n);
    bencher.bench(|| {
        let sys = drivec::assemble::assemble(&m, DofSet::Torsional).expect("assembles");
        assert_eq!(sys.len(), n + 4);
        let modes = drivec::modal::solve(&sys, 20).expect("solves");
        divan::black_box(modes.modes.len())
    });
}

#[divan::bench(args = [9996], sample_count = 10)]
fn assemble_only(bencher: divan::Bencher, n: usize) {
    let m = model(n);
    bencher.bench(|| {
        divan::black_box(
            drivec::assemble::assemble(&m, DofSet::Torsional)
                .expect("assembles")
                .len(),
        )
    });
}
