//! No model that checks clean may panic the simulation, whatever its numbers: a property test
//! puts extreme values (zero, negative, 1e-30, 1e300, ...) into the numeric literals of the
//! shipped examples, and every mutant that still checks clean is simulated over its first
//! 20 ms with its sensitivities, within 20,000 steps. The run either reaches the end with
//! finite outputs or stops with a typed error at a time inside the run.

mod common;

use common::check_text;
use drivec::model::Analysis;
use drivec::simulate::{self, Settings, SimError};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

const EXAMPLES: &[&str] = &[
    include_str!("../examples/two_inertia.drive"),
    include_str!("../examples/chain_8.drive"),
    include_str!("../examples/paper_study.drive"),
];

const VALUES: &[&str] = &[
    "0", "-1", "1e-30", "1e-9", "0.5", "3", "1e9", "1e30", "1e300",
];

/// The byte ranges of the numeric literals of `text`: digits not part of a name (`m1`, `n31`).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let in_name = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if !b[i].is_ascii_digit() || in_name {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
            i += 1;
        }
        if i + 1 < b.len() && b[i] == b'e' && (b[i + 1].is_ascii_digit() || b[i + 1] == b'-') {
            i += 2;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        out.push((start, i));
    }
    out
}

/// Simulates every simulation of a mutant that checks clean; gives how many it ran.
fn simulate_mutant(text: &str) -> usize {
    let (_, checked) = check_text(text);
    let Some(model) = checked.model else {
        return 0;
    };
    let mut simulated = 0;
    for a in &model.analyses {
        let Analysis::Simulate(sim) = a else {
            continue;
        };
        let mut sim = sim.clone();
        // A mutant can be a drive that takes hours (a supply at 1e9 Hz: steps of 2e-11 s, so
        // 1.2e9 of them for these 20 ms), so the run is short and so is its budget; stopping
        // at it is one of the typed errors.
        sim.until = sim.until.min(sim.start + 0.02);
        sim.max_steps = 20_000;
        let span = sim.until - sim.start;
        simulated += 1;
        match simulate::simulate(&model, &sim, &Settings::default()) {
            Ok(run) => {
                // Never silently short: the last output is at the end (the grid adds it).
                let last = *run.times.last().expect("output times");
                assert!(
                    (last - sim.until).abs() <= 1e-9 * span,
                    "stopped at {last} of {}",
                    sim.until
                );
                for s in &run.outputs {
                    assert!(s.values.iter().all(|v| v.is_finite()), "{}", s.label);
                    for d in &s.sensitivities {
                        assert!(d.iter().all(|v| v.is_finite()), "d{}", s.label);
                    }
                }
            }
            Err(SimError::Integration { failure, .. }) => {
                let t = failure.t();
                assert!(t >= sim.start && t <= sim.until, "{failure:?}");
            }
            // The model's own faults (a part it cannot simulate, no steady point): typed.
            Err(_) => {}
        }
    }
    simulated
}

/// 200 mutants; the count of those simulated (their model still checks) must not be zero, or
/// the property would hold of nothing.
#[test]
fn extreme_numbers_never_panic_the_simulation() {
    let mut runner = TestRunner::new(Config {
        cases: 200,
        failure_persistence: None,
        ..Config::default()
    });
    let simulated = std::cell::Cell::new(0usize);
    let strategy = (
        0..EXAMPLES.len(),
        proptest::collection::vec((any::<usize>(), 0..VALUES.len()), 1..3),
    );
    runner
        .run(&strategy, |(which, edits)| {
            let mut text = EXAMPLES[which].to_string();
            for (k, v) in edits {
                let spans = numbers(&text);
                let (s, e) = spans[k % spans.len()];
                text.replace_range(s..e, VALUES[v]);
            }
            simulated.set(simulated.get() + simulate_mutant(&text));
            Ok(())
        })
        .unwrap();
    eprintln!("{} simulations of the 200 mutants ran", simulated.get());
    assert!(
        simulated.get() >= 20,
        "only {} mutants simulated",
        simulated.get()
    );
}
