//! No input may panic the checker. A property test mutates the shipped examples (byte and character
//! edits, truncation, deleted ranges, swapped tokens, duplicated lines) and checks that
//! `check` returns either a model and no error, or at least one error with a valid span (raw
//! byte edits may make the text invalid UTF-8, which is an error like any other), and
//! that rendering the diagnostics succeeds. A few mutants also go through the binary, whose
//! exit code must be 0 or 1.

use drivec::elab::{self, Options};
use drivec::source::SourceDb;
use proptest::prelude::*;

const EXAMPLES: &[&str] = &[
    include_str!("../examples/two_inertia.drive"),
    include_str!("../examples/paper_study.drive"),
    include_str!("../examples/planetary.drive"),
    include_str!("../examples/chain_8.drive"),
];

/// Characters that make interesting edits: punctuation of the grammar, digits, unit letters.
const ALPHABET: &[char] = &[
    '{', '}', '(', ')', '[', ']', ',', ';', '=', ':', '-', '.', '*', '/', '^', '%', '+', '0', '9',
    'e', 'k', 'm', 'x', ' ', '\n', '"', '#', 'µ', 'Ω', '\u{0}',
];

#[derive(Debug, Clone, Copy)]
enum Edit {
    /// A raw byte, possibly making the text invalid UTF-8.
    Byte(usize, u8),
    Replace(usize, char),
    Insert(usize, char),
    Truncate(usize),
    DeleteRange(usize, usize),
    SwapTokens(usize, usize),
    DuplicateLine(usize),
}

fn edit_strategy() -> impl Strategy<Value = Edit> {
    let c = proptest::sample::select(ALPHABET);
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Byte(i, b)),
        (any::<usize>(), c.clone()).prop_map(|(i, c)| Edit::Replace(i, c)),
        (any::<usize>(), c).prop_map(|(i, c)| Edit::Insert(i, c)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Edit::DeleteRange(i, n)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapTokens(a, b)),
        any::<usize>().prop_map(Edit::DuplicateLine),
    ]
}

/// Applies an edit; text that is no longer UTF-8 comes back as bytes.
fn apply_bytes(text: &[u8], edit: &Edit) -> Vec<u8> {
    match (*edit, std::str::from_utf8(text)) {
        (Edit::Byte(i, b), _) => {
            let mut v = text.to_vec();
            if !v.is_empty() {
                let k = i % v.len();
                v[k] = b;
            }
            v
        }
        (_, Ok(t)) => apply(t, edit).into_bytes(),
        (_, Err(_)) => text.to_vec(),
    }
}

fn apply(text: &str, edit: &Edit) -> String {
    let chars: Vec<char> = text.chars().collect();
    let n = chars.len().max(1);
    match *edit {
        Edit::Byte(..) => text.to_string(),
        Edit::Replace(i, c) => {
            let mut v = chars.clone();
            if !v.is_empty() {
                v[i % n] = c;
            }
            v.into_iter().collect()
        }
        Edit::Insert(i, c) => {
            let mut v = chars.clone();
            v.insert(i % (chars.len() + 1), c);
            v.into_iter().collect()
        }
        Edit::Truncate(i) => chars[..i % (chars.len() + 1)].iter().collect(),
        Edit::DeleteRange(i, len) => {
            let s = i % n;
            let e = (s + len).min(chars.len());
            chars[..s].iter().chain(chars[e..].iter()).collect()
        }
        Edit::SwapTokens(a, b) => {
            let mut toks: Vec<&str> = text.split(' ').collect();
            let m = toks.len();
            toks.swap(a % m, b % m);
            toks.join(" ")
        }
        Edit::DuplicateLine(i) => {
            let mut lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let k = i % lines.len();
                lines.insert(k, lines[k]);
            }
            lines.join("\n")
        }
    }
}

fn assert_clean_outcome(text: &str) {
    assert_clean_bytes(text.as_bytes())
}

fn assert_clean_bytes(bytes: &[u8]) {
    let mut db = SourceDb::new();
    let checked = elab::check_bytes(&mut db, "mutant.drive", bytes, &Options::default());
    let errors = checked.diagnostics.iter().filter(|d| d.is_error()).count();
    assert_eq!(
        checked.model.is_some(),
        errors == 0,
        "a model exactly when there is no error"
    );
    for d in &checked.diagnostics {
        let span = d
            .primary_span()
            .expect("every diagnostic has a primary span");
        let src = db.text(span.source);
        assert!(
            span.start <= span.end && (span.end as usize) <= src.len(),
            "span inside the text"
        );
        assert!(
            src.is_char_boundary(span.start as usize) && src.is_char_boundary(span.end as usize)
        );
        assert!(!d.help.is_empty(), "{} has a help line", d.code);
    }
    let _ = drivec::diag::render_plain(&db, &checked.diagnostics);
    let _ = drivec::diag::render_json_lines(&db, &checked.diagnostics);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_examples_never_panic(which in 0..EXAMPLES.len(), edits in proptest::collection::vec(edit_strategy(), 1..4)) {
        let mut text = EXAMPLES[which].as_bytes().to_vec();
        for e in &edits {
            text = apply_bytes(&text, e);
        }
        assert_clean_bytes(&text);
    }
}

#[test]
fn odd_inputs_never_panic() {
    for text in [
        "",
        "\n",
        "}",
        "{",
        "drive",
        "drive {",
        "drive d",
        "drive d {",
        "drive d { rigid }",
        "///",
        "//!",
        "/*",
        "1",
        "import",
        "import .",
        "design x = 1 in",
        "drive d { rigid n { inertia = 1e999 kg*m^2 } }",
        "drive d { rigid n { inertia = (((((1))))) } }",
        "drive d { rigid n { inertia = 1 kg*m^99999999999 } }",
        "drive d { rigid n { inertia = 1 kg^-128*m^127 } }",
        "\u{FEFF}drive d {}",
        "drive d {} drive e {}",
    ] {
        assert_clean_outcome(text);
    }
    let deep = format!(
        "drive d {{ rigid n {{ inertia = {}1{} kg*m^2 }} }}",
        "(".repeat(200),
        ")".repeat(200)
    );
    assert_clean_outcome(&deep);
}

#[test]
fn the_binary_exits_0_or_1_on_mutants() {
    let dir = std::env::temp_dir().join(format!("drivec-no-panic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let edits = [
        Edit::Byte(700, 0xC3),
        Edit::Truncate(500),
        Edit::Replace(300, '{'),
        Edit::DeleteRange(100, 30),
        Edit::SwapTokens(10, 40),
    ];
    for (i, e) in edits.iter().enumerate() {
        let path = dir.join(format!("m{i}.drive"));
        std::fs::write(&path, apply_bytes(EXAMPLES[1].as_bytes(), e)).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_drivec"))
            .args(["check", "--color", "never"])
            .arg(&path)
            .output()
            .unwrap();
        let code = out.status.code();
        assert!(
            matches!(code, Some(0) | Some(1)),
            "exit {code:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if code == Some(1) {
            assert!(String::from_utf8_lossy(&out.stderr).contains("error["));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
