//! Times one DOL start of the peers' chain: `cargo run --release --example sim_bench -- N P`.
use drivec::model::{Analysis, DesignId};
use drivec::simulate::{simulate, Settings};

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
    let mut sim = m
        .analyses
        .iter()
        .find_map(|a| match a {
            Analysis::Simulate(s) => Some(s.clone()),
            _ => None,
        })
        .expect("a simulate block");
    if let Ok(u) = std::env::var("UNTIL") {
        sim.until = u.parse().expect("UNTIL in seconds");
    }
    let only = std::env::var("ONLY").ok();
    let names: Vec<&str> = match &only {
        Some(o) => vec![o.as_str()],
        None => ORDER[..p].to_vec(),
    };
    let ids = names
        .iter()
        .map(|name| DesignId(m.designs.iter().position(|d| d.name == *name).unwrap()))
        .collect();
    let settings = Settings {
        sensitivities: Some(ids),
        ..Settings::default()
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
        "N = {n}, P = {p}: {elapsed:.3} s, {:?}, state {print:016x}",
        run.stats
    );
}
