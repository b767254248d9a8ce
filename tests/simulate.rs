//! The coupled transient against the peers' independent reference, closed forms and
//! finite differences of whole simulations.

mod common;

use common::model;
use drivec::model::*;
use drivec::simulate::{self, Settings};

fn first_simulation(m: &Model) -> &Simulate {
    m.analyses
        .iter()
        .find_map(|a| match a {
            Analysis::Simulate(s) => Some(s),
            _ => None,
        })
        .expect("a simulate block")
}

/// The reference's CSV: t, w_rotor, M_el, T_safety, |i_s|.
fn reference() -> Vec<[f64; 5]> {
    let text = std::fs::read_to_string("tests/data/peers_reference_N8.csv").unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

/// The DOL start of the peers' N = 8 chain follows their Radau reference (rtol 1e-10): the
/// safety-shaft torque within 1e-3 of its peak at rtol 1e-6, on all 2001 points.
#[test]
fn chain_start_matches_the_peers_reference() {
    let m = model(&std::fs::read_to_string("examples/chain_8.drive").unwrap());
    let mut sim = first_simulation(&m).clone();
    sim.sensitivities.clear();
    let run = simulate::simulate(&m, &sim, &Settings::default()).unwrap();
    let r = reference();
    assert_eq!(run.times.len(), r.len());
    let col = |label: &str| {
        &run.outputs
            .iter()
            .find(|s| s.label == label)
            .unwrap_or_else(|| panic!("{label}"))
            .values
    };
    let (ts, w, me, i) = (
        col("torque(safety)"),
        col("speed(rotor)"),
        col("torque(m1)"),
        col("current(m1)"),
    );
    let peak = r.iter().fold(0.0f64, |a, x| a.max(x[3].abs()));
    let mut worst = [0.0f64; 4];
    for (k, x) in r.iter().enumerate() {
        assert!((run.times[k] - x[0]).abs() < 1e-12);
        worst[0] = worst[0].max((ts[k] - x[3]).abs() / peak);
        worst[1] = worst[1].max((w[k] - x[1]).abs() / 157.08);
        worst[2] = worst[2].max((me[k] - x[2]).abs() / 10546.6);
        worst[3] = worst[3].max((i[k] * 3f64.sqrt() - x[4]).abs() / 5244.8);
    }
    eprintln!("worst deviations {worst:?}, stats {:?}", run.stats);
    assert!(
        worst[0] < 1e-3,
        "safety torque off by {} of its peak",
        worst[0]
    );
    assert!(worst.iter().all(|w| *w < 1e-3), "{worst:?}");
}
