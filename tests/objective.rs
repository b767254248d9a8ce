//! Peak objectives and the sensitivity study: the gradients of every objective peak against
//! differences of whole simulations, and the study's predicted changes against re-simulation.

mod common;

use common::{model, with_design};
use drivec::model::blocks;
use drivec::model::*;
use drivec::objective;

/// The peers' chain over its first 0.3 s with a sensitivity block on its two largest
/// safety-torque peaks and the largest air-gap torque peak.
pub fn chain_with_study() -> String {
    let text = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let text = text.replace("until = 2 s, rtol = 1e-6", "until = 0.3 s, rtol = 1e-9");
    format!(
        "{text}
sensitivity peaks {{
    simulation = startup
    objective = peaks(torque(safety)^2, count = 2, window = 0 s .. 0.3 s)
    vary Lm, Rr, k_s, J0
    increase = 0.1 %
}}
"
    )
}

fn study(text: &str) -> objective::Study {
    let m = model(text);
    let block = blocks::find::<Sensitivity>(&m, None).cloned().unwrap();
    objective::sensitivity_study(&m, &block, &mut |_| {}).unwrap()
}

/// dpsi/db of every peak against central differences of the whole simulation (the peaks found
/// again in each run), to 1e-4 relative; and the predicted change for +0.1 % against the change a
/// re-simulation gives, to the second-order remainder (J0 has a curvature of about
/// 16 psi/b^2, so 1e-5 absolute at +0.1 %).
#[test]
fn objective_gradients_and_predictions_match_resimulation() {
    let text = chain_with_study();
    let s = study(&text);
    assert_eq!(s.peaks.len(), 2);
    let h = 1e-3;
    let mut compared = 0;
    for (k, (name, b, _)) in s.vary.iter().enumerate() {
        let at = |f: f64| study(&with_design(&text, name, f));
        let (up, down) = (at(1.0 + h), at(1.0 - h));
        let plus = at(1.001);
        for (i, p) in s.peaks.iter().enumerate() {
            assert_eq!(up.peaks[i].rank, p.rank);
            let fd = (up.peaks[i].psi - down.peaks[i].psi) / (2.0 * h * b);
            let err = (p.gradient[k] - fd).abs() / (p.psi / b);
            eprintln!(
                "{} #{} d/d{name}: {:.6e} vs {fd:.6e} ({err:.1e} of psi/b)",
                p.label, p.rank, p.gradient[k]
            );
            assert!(err < 1e-4, "{name}: {} vs {fd}", p.gradient[k]);
            // The same peak in time: at +0.1 % the ranking of nearby peaks may swap.
            let Some(same) = plus
                .peaks
                .iter()
                .filter(|q| (q.t - p.t).abs() < 2e-3)
                .min_by(|a, b| (a.t - p.t).abs().total_cmp(&(b.t - p.t).abs()))
            else {
                continue;
            };
            compared += 1;
            let actual = same.value.abs() / p.value.abs() - 1.0;
            let predicted = s.predicted[i][k];
            eprintln!("  +0.1 %: predicted {predicted:.3e}, re-simulated {actual:.3e}");
            assert!(
                (actual - predicted).abs() < 0.05 * predicted.abs() + 1e-5,
                "{name}: predicted {predicted}, actual {actual}"
            );
        }
    }
    assert!(compared >= 6, "{compared} predictions compared");
}
