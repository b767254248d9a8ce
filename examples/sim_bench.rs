//! Times one DOL start of the peers' chain: `cargo run --release --example sim_bench -- N P`.
//!
//! Environment: `UNTIL` (end time, s), `ONLY` (one design variable instead of the first P),
//! `TIGHT` (rtol 1e-10, atol 1e-12: a reference for accuracy), `REF` (the peers'
//! `reference_fd_N{N}.json`: prints the error of the peak sensitivities against it) and
//! `TABLE` (with `REF`: prints each relative peak sensitivity), `RTOL` (another rtol: a
//! change of 1e-12 relative shows how far the step count moves with rounding alone) and
//! `ATOL`.
use drivec::model::blocks;
use drivec::model::{DesignId, Simulate};
use drivec::simulate::{simulate, Sensitivities, Settings};

const ORDER: [&str; 10] = [
    "Lm", "Rr", "k_s", "Ls", "Rs", "J0", "k_z", "beta", "Rp", "Lp",
];

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("N P"))
        .collect();
    let (n, p) = (args[0], args[1]);
    let mut db = drivec::source::SourceDb::new();
    let id = db.add("chain.drive", drivec::generate::chain(n));
    let m = drivec::elab::check(&mut db, id, &Default::default())
        .model
        .expect("checks");
    let mut sim = blocks::find::<Simulate>(&m, None)
        .cloned()
        .expect("a simulate block");
    if let Ok(u) = std::env::var("UNTIL") {
        sim.until = u.parse().expect("UNTIL in seconds");
    }
    let only = std::env::var("ONLY").ok();
    let names: Vec<&str> = match &only {
        Some(o) => vec![o.as_str()],
        None => ORDER[..p].to_vec(),
    };
    let ids: Vec<DesignId> = names
        .iter()
        .map(|name| DesignId(m.designs.iter().position(|d| d.name == *name).unwrap()))
        .collect();
    let tight = std::env::var("TIGHT").is_ok();
    let settings = Settings {
        sensitivities: Sensitivities::To(ids.clone()),
        rtol: match std::env::var("RTOL") {
            Ok(r) => Some(r.parse().expect("RTOL a number")),
            Err(_) => tight.then_some(1e-10),
        },
        atol: match std::env::var("ATOL") {
            Ok(a) => Some(a.parse().expect("ATOL a number")),
            Err(_) => tight.then_some(1e-12),
        },
    };
    let t = std::time::Instant::now();
    let run = simulate(&m, &sim, &settings).expect("simulates");
    let elapsed = t.elapsed().as_secs_f64();
    // A fingerprint of the final state and sensitivities: a change that should not alter the
    // arithmetic shows the same one.
    let print = run
        .final_state
        .iter()
        .fold(0xcbf2_9ce4_8422_2325u64, |h, v| {
            (h ^ v.to_bits()).wrapping_mul(0x100_0000_01b3)
        });
    println!(
        "N = {n}, P = {p}: {elapsed:.3} s, {:?}, state {print:016x}, largest error (state, sensitivities) {:?}",
        run.stats, run.leading_errors
    );
    // With REF (the peers' `reference_fd_N{N}.json`): the largest error of the relative
    // sensitivities (b / T) dT/db of the three largest safety-torque peaks, the peers' own
    // accuracy figure.
    if let Ok(path) = std::env::var("REF") {
        let text = std::fs::read_to_string(path).expect("REF readable");
        let fd: serde_json::Value = serde_json::from_str(&text).expect("REF is JSON");
        let peaks = drivec::simulate::peaks::largest(&run.peaks[0], 3, (0.0, 0.3));
        let ref_t = fd["peaks_t"].as_array().expect("peaks_t");
        let table = std::env::var("TABLE").is_ok();
        let mut worst = 0.0f64;
        for (k, (name, id)) in names.iter().zip(&ids).enumerate() {
            let b = m.designs[id.0].nominal;
            let rel = fd["sens"][name]["rel_sens"].as_array().expect("rel_sens");
            for (t, r) in ref_t.iter().zip(rel) {
                let t = t.as_f64().expect("time");
                let p = peaks
                    .iter()
                    .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                    .expect("three peaks");
                let exact = p.gradient[k] / (2.0 * p.value) * b / p.value;
                worst = worst.max((exact - r.as_f64().expect("number")).abs());
                if table {
                    println!("{name} {t:.6} {exact:.9e}");
                }
            }
        }
        println!("max abs error of the relative peak sensitivities: {worst:.2e}");
    }
}
