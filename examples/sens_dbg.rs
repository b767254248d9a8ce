use drivec::model::*;
use drivec::simulate::{self, Settings};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = &args[1];
    let rtol: f64 = args[2].parse().unwrap();
    let text = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let mk = |f: f64| {
        let mut out = String::new();
        for line in text.lines() {
            let prefix = format!("design {name} = ");
            if let Some(rest) = line.strip_prefix(&prefix) {
                let (num, tail) = rest.split_once(' ').unwrap();
                let v: f64 = num.parse().unwrap();
                out.push_str(&format!("{prefix}{:e} {tail}\n", v * f));
            } else {
                out.push_str(line);
                out.push('\n');
            }
        }
        let mut db = drivec::source::SourceDb::new();
        let id = db.add("x", out);
        drivec::elab::check(&mut db, id, &Default::default())
            .model
            .unwrap()
    };
    let m = mk(1.0);
    let mut sim = m
        .analyses
        .iter()
        .find_map(|a| match a {
            Analysis::Simulate(s) => Some(s.clone()),
            _ => None,
        })
        .unwrap();
    sim.until = 0.3;
    sim.grid = Some(0.01);
    let id = DesignId(m.designs.iter().position(|d| d.name == *name).unwrap());
    let st = Settings {
        rtol: Some(rtol),
        atol: Some(rtol * 1e-2),
        sensitivities: Some(
            args[3..]
                .iter()
                .map(|n| DesignId(m.designs.iter().position(|d| d.name == *n).unwrap()))
                .collect(),
        ),
    };
    let run = simulate::simulate(&m, &sim, &st).unwrap();
    eprintln!("{:?}", run.stats);
    let plain = Settings {
        sensitivities: Some(vec![]),
        ..st.clone()
    };
    let h = 1e-3;
    let b = m.designs[id.0].nominal;
    let rp = simulate::simulate(&mk(1.0 + h), &sim, &plain).unwrap();
    let rm = simulate::simulate(&mk(1.0 - h), &sim, &plain).unwrap();
    for j in (0..run.times.len()).step_by(3) {
        let fd = (rp.outputs[0].values[j] - rm.outputs[0].values[j]) / (2.0 * h * b);
        println!(
            "{:.3} {:+.6e} {:+.6e}  speed {:+.6e} {:+.6e}",
            run.times[j],
            run.outputs[0].sens[0][j],
            fd,
            run.outputs[1].sens[0][j],
            (rp.outputs[1].values[j] - rm.outputs[1].values[j]) / (2.0 * h * b)
        );
    }
}
