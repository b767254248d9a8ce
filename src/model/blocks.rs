//! The analysis blocks of a model by kind: the one place that picks a block out of
//! [`Model::analyses`], by name for the command line's `--analysis`, and by index for the
//! studies and optimizations, each of which runs a simulate block.

use super::{Analysis, AnalysisId, Model, Modes, Optimize, Sensitivity, Simulate};

/// One kind of analysis block, as [`Model::analyses`] holds it.
pub trait AnalysisBlock: Sized + 'static {
    /// The block's keyword in a `.drive` file.
    const KEYWORD: &'static str;
    /// The block, when `a` is one of this kind.
    fn of(a: &Analysis) -> Option<&Self>;
    fn name(&self) -> &str;
}

impl AnalysisBlock for Simulate {
    const KEYWORD: &'static str = "simulate";
    fn of(a: &Analysis) -> Option<&Self> {
        match a {
            Analysis::Simulate(s) => Some(s),
            _ => None,
        }
    }
    fn name(&self) -> &str {
        &self.name
    }
}

impl AnalysisBlock for Modes {
    const KEYWORD: &'static str = "modes";
    fn of(a: &Analysis) -> Option<&Self> {
        match a {
            Analysis::Modes(m) => Some(m),
            _ => None,
        }
    }
    fn name(&self) -> &str {
        &self.name
    }
}

impl AnalysisBlock for Sensitivity {
    const KEYWORD: &'static str = "sensitivity";
    fn of(a: &Analysis) -> Option<&Self> {
        match a {
            Analysis::Sensitivity(s) => Some(s),
            _ => None,
        }
    }
    fn name(&self) -> &str {
        &self.name
    }
}

impl AnalysisBlock for Optimize {
    const KEYWORD: &'static str = "optimize";
    fn of(a: &Analysis) -> Option<&Self> {
        match a {
            Analysis::Optimize(o) => Some(o),
            _ => None,
        }
    }
    fn name(&self) -> &str {
        &self.name
    }
}

/// Every block of kind `T`, in the order written.
pub fn all<T: AnalysisBlock>(model: &Model) -> impl Iterator<Item = &T> {
    model.analyses.iter().filter_map(T::of)
}

/// The block of kind `T` named `name`, or the first of its kind without a name.
pub fn find<'m, T: AnalysisBlock>(model: &'m Model, name: Option<&str>) -> Option<&'m T> {
    let mut blocks = all::<T>(model);
    match name {
        Some(n) => blocks.find(|b| b.name() == n),
        None => blocks.next(),
    }
}

/// The simulate block at `index` of [`Model::analyses`], which a sensitivity or optimize
/// block runs.
pub fn simulation(model: &Model, id: AnalysisId) -> &Simulate {
    match &model.analyses[id.0] {
        Analysis::Simulate(s) => s,
        _ => unreachable!("the elaborator points every study and optimization at a simulate block"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elab::{self, Options};
    use crate::source::SourceDb;

    fn model(text: &str) -> Model {
        let mut db = SourceDb::new();
        let checked = elab::check_bytes(&mut db, "t.drive", text.as_bytes(), &Options::default());
        checked.model.expect("the test model elaborates")
    }

    #[test]
    fn blocks_are_found_by_kind_and_name_in_the_order_written() {
        let m = model(include_str!("../../examples/planetary.drive"));
        let names: Vec<&str> = all::<Modes>(&m).map(AnalysisBlock::name).collect();
        assert_eq!(names, ["planar", "torsional"]);
        assert_eq!(
            find::<Modes>(&m, None).map(AnalysisBlock::name),
            Some("planar")
        );
        assert_eq!(
            find::<Modes>(&m, Some("torsional")).map(AnalysisBlock::name),
            Some("torsional")
        );
        assert!(find::<Modes>(&m, Some("none")).is_none());
        assert!(find::<Simulate>(&m, None).is_none());
    }
}
