//! Overlays: `design` declarations that replace the model's, as `drivec optimize` writes them.

use drivec::elab::{self, Options, Overlay};
use drivec::model::Axis;
use drivec::source::SourceDb;

fn check(overlay: &str) -> (SourceDb, elab::Checked) {
    let mut db = SourceDb::new();
    let text = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let id = db.add("chain.drive", text);
    let opts = Options {
        overlay: Some(Overlay {
            name: "best.drive".into(),
            text: overlay.into(),
        }),
        ..Default::default()
    };
    let c = elab::check(&mut db, id, &opts);
    (db, c)
}

#[test]
fn an_overlay_replaces_nominal_and_bounds_and_reaches_the_parameters() {
    let (_, c) = check("design k_s = 3.5e5 N*m/rad in 1e5 N*m/rad .. 4e5 N*m/rad\n");
    let m = c.model.expect("clean");
    let k = m.designs.iter().find(|d| d.name == "k_s").unwrap();
    assert_eq!((k.nominal, k.lower, k.upper), (3.5e5, 1e5, 4e5));
    let safety = m.springs.iter().find(|s| s.name == "safety").unwrap();
    let torsion = safety.stiffness[Axis::Torsion.index()]
        .as_ref()
        .expect("a torsional stiffness");
    assert_eq!(torsion.value, 3.5e5);
    // The others keep their declarations.
    let lm = m.designs.iter().find(|d| d.name == "Lm").unwrap();
    assert_eq!(lm.nominal, 0.014335558887631342);
}

#[test]
fn bad_overlays_point_into_the_overlay() {
    for (text, what) in [
        (
            "design k_x = 3e5 N*m/rad in 1e5 N*m/rad .. 4e5 N*m/rad\n",
            "not a design variable",
        ),
        ("const a = 2 m\n", "only `design` declarations"),
        (
            "design k_s = 5e5 N*m/rad in 1e5 N*m/rad .. 4e5 N*m/rad\n",
            "outside its bounds",
        ),
        ("design k_s = 5e5 H in 1e5 H .. 6e5 H\n", "expected"),
    ] {
        let (db, c) = check(text);
        assert!(c.model.is_none(), "{text}");
        let d = c
            .diagnostics
            .iter()
            .find(|d| d.message.contains(what) || d.labels.iter().any(|l| l.message.contains(what)))
            .unwrap_or_else(|| {
                panic!(
                    "{text}: {}",
                    drivec::diag::render_plain(&db, &c.diagnostics)
                )
            });
        let span = d.labels[0].span;
        assert_eq!(db.name(span.source), "best.drive", "{text}");
    }
}
