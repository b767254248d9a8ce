//! Golden diagnostics: every `tests/ui/*.drive` is checked and its rendered, uncoloured
//! diagnostics compared with `tests/ui/*.stderr`. A case must produce an error, except the
//! `warn_*` cases, which must produce warnings and no error. `BLESS=1 cargo test --test ui` rewrites the
//! snapshots; review the diff before committing. A case `NAME.drive` with a `NAME.overlay` beside
//! it is checked with that overlay. A case `modes_NAME.drive` (or `warn_modes_NAME.drive`) must
//! check clean; its first `modes` block is then run (the coupled modes where it says
//! `motor = coupled`), and its failure (or its warnings) rendered as `drivec modes` prints them,
//! with code and help line, is the snapshot.

use drivec::elab::{self, Options, Overlay};
use drivec::model::blocks;
use drivec::source::SourceDb;
use std::path::Path;

fn render(path: &Path) -> (String, Vec<drivec::diag::Diagnostic>) {
    let bytes = std::fs::read(path).expect("readable test file");
    let mut db = SourceDb::new();
    let name = format!("tests/ui/{}", path.file_name().unwrap().to_string_lossy());
    let overlay = path.with_extension("overlay");
    let opts = Options {
        overlay: std::fs::read_to_string(&overlay).ok().map(|text| Overlay {
            name: format!(
                "tests/ui/{}",
                overlay.file_name().unwrap().to_string_lossy()
            ),
            text,
        }),
        ..Default::default()
    };
    let checked = elab::check_bytes(&mut db, &name, &bytes, &opts);
    let out = drivec::diag::render_plain(&db, &checked.diagnostics);
    (out, checked.diagnostics)
}

/// Codes no input that checks clean can produce, with the reason: each is still documented
/// and has its own test.
const UNREACHABLE: &[(&str, &str)] = &[(
    "E0450",
    "assembling a checked model cannot fail (modal::error's tests raise it)",
)];

/// `modes_*` cases: the first `modes` block's failure, or its warnings, as `drivec modes`
/// renders them; the codes they carry; whether the run failed.
fn run_modes(path: &Path) -> (String, Vec<&'static str>, bool) {
    let text = std::fs::read_to_string(path).expect("readable test file");
    let mut db = SourceDb::new();
    let id = db.add("case.drive", text);
    let checked = elab::check(&mut db, id, &Options::default());
    let model = checked
        .model
        .unwrap_or_else(|| panic!("{} must check clean", path.display()));
    let block = blocks::find::<drivec::model::Modes>(&model, None)
        .unwrap_or_else(|| panic!("{} needs a modes block", path.display()));
    if block.coupled {
        return match drivec::linearize::coupled_modes(&model, block.dofs, block.count) {
            Err(e) => (
                format!("error[{}]: {e}\n  = help: {}\n", e.code(), e.hint()),
                vec![e.code()],
                true,
            ),
            Ok(r) => {
                let out = r
                    .warnings
                    .iter()
                    .map(|w| format!("warning[{}]: {w}\n  = help: {}\n", w.code(), w.hint()))
                    .collect();
                (out, r.warnings.iter().map(|w| w.code()).collect(), false)
            }
        };
    }
    match drivec::modal::modes(&model, block.dofs, block.count) {
        Err(e) => (
            format!("error[{}]: {e}\n  = help: {}\n", e.code(), e.hint()),
            vec![e.code()],
            true,
        ),
        Ok(r) => {
            let out = r
                .warnings
                .iter()
                .map(|w| format!("warning[{}]: {w}\n  = help: {}\n", w.code(), w.hint()))
                .collect();
            (out, r.warnings.iter().map(|w| w.code()).collect(), false)
        }
    }
}

#[test]
fn golden_diagnostics() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/ui exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "drive"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 40,
        "expected at least 40 ui cases, found {}",
        files.len()
    );
    let bless = std::env::var_os("BLESS").is_some();
    let mut failures = Vec::new();
    let mut codes_seen = std::collections::BTreeSet::new();
    for f in &files {
        let name = f.file_name().unwrap_or_default().to_string_lossy();
        let modes_case = name.starts_with("modes_") || name.starts_with("warn_modes_");
        if modes_case {
            let (out, codes, failed) = run_modes(f);
            assert!(!codes.is_empty(), "{} gives no diagnostic", f.display());
            assert_eq!(failed, name.starts_with("modes_"), "{}", f.display());
            for c in codes {
                assert!(drivec::codes::lookup(c).is_some(), "undocumented code {c}");
                codes_seen.insert(c);
            }
            compare(f, &out, bless, &mut failures);
            continue;
        }
        let (out, diags) = render(f);
        let warn_case = f
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("warn_"));
        if warn_case {
            assert!(
                !diags.is_empty() && diags.iter().all(|d| !d.is_error()),
                "{} must give warnings and no error",
                f.display()
            );
        } else {
            assert!(
                diags.iter().any(|d| d.is_error()),
                "{} must contain an error",
                f.display()
            );
        }
        for d in &diags {
            codes_seen.insert(d.code);
            assert!(
                d.primary_span().is_some(),
                "{}: {} has no primary span",
                f.display(),
                d.code
            );
            assert!(
                !d.help.is_empty(),
                "{}: {} has no help line",
                f.display(),
                d.code
            );
            assert!(
                drivec::codes::lookup(d.code).is_some(),
                "{}: undocumented code {}",
                f.display(),
                d.code
            );
        }
        compare(f, &out, bless, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Every documented code is exercised by some case.
    let missing: Vec<&str> = drivec::codes::CODES
        .iter()
        .map(|c| c.code)
        .filter(|c| !codes_seen.contains(c) && !UNREACHABLE.iter().any(|u| u.0 == *c))
        .collect();
    assert!(missing.is_empty(), "codes without a ui case: {missing:?}");
}

/// Compares `out` with the case's snapshot (or writes it when blessing).
fn compare(f: &Path, out: &str, bless: bool, failures: &mut Vec<String>) {
    let snap = f.with_extension("stderr");
    if bless {
        std::fs::write(&snap, out).expect("write snapshot");
        return;
    }
    match std::fs::read_to_string(&snap) {
        Ok(expected) if expected == out => {}
        Ok(expected) => failures.push(format!(
            "{}: output differs\n--- expected\n{expected}\n--- found\n{out}",
            f.display()
        )),
        Err(_) => failures.push(format!(
            "{}: no snapshot; run with BLESS=1\n{out}",
            f.display()
        )),
    }
}
