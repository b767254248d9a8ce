//! "Did you mean" for names, keys and units.
//!
//! Its cost is bounded, whatever the input: words and candidates longer than
//! [`MAX_WORD_CHARS`] get no suggestion, a candidate whose length alone puts it too far is
//! not compared, and one elaboration compares at most [`BUDGET`] character pairs in all (a
//! file with 20,000 misspelled names among 20,000 declared ones would otherwise compare 400
//! million pairs of names). Past the budget, messages go without their "did you mean".

use std::cell::Cell;

/// The longest word that gets a suggestion: longer names are not typos of short ones.
pub const MAX_WORD_CHARS: usize = 64;

/// Character pairs compared per elaboration, about a tenth of a second.
pub const BUDGET: usize = 50_000_000;

thread_local! {
    static LEFT: Cell<usize> = const { Cell::new(BUDGET) };
}

/// Gives the elaboration that starts now the whole budget (elaborations on one thread
/// follow each other; each starts with its own).
pub fn reset_budget() {
    LEFT.with(|l| l.set(BUDGET));
}

/// Whether suggestions are still computed, so that a caller can skip gathering candidates.
pub fn has_budget() -> bool {
    LEFT.with(|l| l.get() > 0)
}

/// Takes `cost` from the budget; false when it is spent.
fn spend(cost: usize) -> bool {
    LEFT.with(|l| {
        let left = l.get();
        l.set(left.saturating_sub(cost));
        left >= cost
    })
}

/// The candidate closest to `word`, if it is close enough to be a plausible typo.
pub fn closest<'a, I>(word: &str, candidates: I) -> Option<String>
where
    I: IntoIterator<Item = &'a str>,
{
    let len = word.chars().count();
    if len > MAX_WORD_CHARS || !has_budget() {
        return None;
    }
    let lower = word.to_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let c_len = c.chars().count();
        let limit = (len.max(c_len) / 3).max(1);
        if c_len > MAX_WORD_CHARS || len.abs_diff(c_len) > limit {
            continue;
        }
        let c_lower = c.to_lowercase();
        let d = if c_lower == lower {
            0
        } else if spend((len + 1) * (c_len + 1)) {
            distance(&lower, &c_lower)
        } else {
            return None;
        };
        // Among equally close candidates, prefer the one whose letters match in case.
        let case = |x: &str| x.chars().zip(word.chars()).filter(|(a, b)| a != b).count();
        if d <= limit
            && best.is_none_or(|(bd, bc)| d < bd || (d == bd && (case(c), c) < (case(bc), bc)))
        {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c.to_string())
}

/// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// ", did you mean `x`?" or nothing.
pub fn did_you_mean<'a, I>(word: &str, candidates: I) -> String
where
    I: IntoIterator<Item = &'a str>,
{
    match closest(word, candidates) {
        Some(c) => format!("; did you mean `{c}`?"),
        None => String::new(),
    }
}

/// A name as a message quotes it: at most [`MAX_WORD_CHARS`] characters, then `…` and how
/// many more there are.
pub fn clip(name: &str) -> std::borrow::Cow<'_, str> {
    match name.char_indices().nth(MAX_WORD_CHARS) {
        None => name.into(),
        Some((cut, _)) => format!("{}… ({} characters)", &name[..cut], name.chars().count()).into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_typos() {
        reset_budget();
        assert_eq!(closest("n32", ["n31", "n1", "m1"]), Some("n31".into()));
        assert_eq!(
            closest("inertai", ["inertia", "mass"]),
            Some("inertia".into())
        );
        assert_eq!(closest("mOhm", ["mohm", "ohm"]), Some("mohm".into()));
        assert_eq!(closest("xyz", ["inertia", "mass"]), None);
        assert_eq!(closest("mh", ["MH", "mH"]), Some("mH".into()));
    }

    #[test]
    fn the_cost_is_bounded() {
        reset_budget();
        let long = "x".repeat(1 << 20);
        let start = std::time::Instant::now();
        assert_eq!(closest(&long, ["m", "kg", &long[1..]]), None);
        let names: Vec<String> = (0..2_000).map(|i| format!("node{i}")).collect();
        let mut found = 0;
        for i in 0..2_000 {
            found += usize::from(
                closest(&format!("nod{i}"), names.iter().map(String::as_str)).is_some(),
            );
        }
        // 2,000 x 2,000 comparisons of about 36 pairs each: more than the budget, which then
        // ends the suggestions instead of the time growing with the square of the file.
        assert!(found > 100 && found < 2_000, "{found}");
        assert!(!has_budget());
        assert!(start.elapsed().as_secs_f64() < 5.0);
        reset_budget();
        assert!(has_budget());
    }

    #[test]
    fn long_names_are_clipped_in_messages() {
        assert_eq!(clip("n1"), "n1");
        let long = "y".repeat(100);
        let c = clip(&long);
        assert!(c.starts_with(&"y".repeat(64)) && c.ends_with("… (100 characters)"));
    }
}
