//! The abstract syntax tree of a `.drive` file. Plain data; every node has a [`Span`].
//! Names are not resolved and units are not interpreted here: that is the elaborator's job.

use crate::source::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// `a.b.c`: a name, or a name inside an imported module.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub parts: Vec<Ident>,
    /// `s1[2]`: the index of a generated node.
    pub index: Option<u64>,
    pub span: Span,
}

impl Path {
    pub fn text(&self) -> String {
        let base = self
            .parts
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(".");
        match self.index {
            Some(i) => format!("{base}[{i}]"),
            None => base,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct File {
    pub docs: Vec<String>,
    pub entries: Vec<Entry>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The `///` lines before the entry, without the slashes.
    pub docs: Vec<String>,
    pub kind: EntryKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum EntryKind {
    Import(Import),
    Const {
        name: Ident,
        value: Expr,
    },
    /// Boxed: the three values would make every entry (most are properties) twice as large.
    Design {
        name: Ident,
        nominal: Box<Expr>,
        lower: Box<Expr>,
        upper: Box<Expr>,
    },
    /// `key = value`
    Property {
        key: Ident,
        value: Expr,
    },
    Block(Block),
    /// `minimize [max] value`
    Minimize {
        keyword: Span,
        value: Expr,
    },
    /// `vary a, b, c`
    Vary {
        keyword: Span,
        names: Vec<Ident>,
    },
    /// `require measure <= limit` (also `>=`, `outside a .. b`, `in a .. b`)
    Require {
        keyword: Span,
        measure: Expr,
        relation: Relation,
        relation_span: Span,
        limit: Expr,
    },
    /// Text that did not parse; its syntax error has been reported.
    Error,
}

/// How a `require` statement bounds its measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    AtMost,
    AtLeast,
    Outside,
    Within,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// The module path and, for `import a.b`, the item as its last part.
    pub path: Vec<Ident>,
    pub items: ImportItems,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ImportItems {
    /// `import materials.steel` (the item is the last part of the path) or `import materials`.
    Path,
    /// `import materials.{steel, cast_iron}`
    List(Vec<Ident>),
    /// `import materials.*`
    All(Span),
}

/// `kind name? header? { body }`: every declaration that is not a property.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub kind: Ident,
    pub name: Option<Ident>,
    pub header: Option<Header>,
    pub body: Option<Vec<Entry>>,
    /// The `{ ... }` of the body, for diagnostics about it as a whole.
    pub body_span: Option<Span>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Header {
    /// `: a -- b`
    Connect(Path, Path),
    /// `: model`
    Model(Path),
    /// `on node`
    On(Path),
    /// `fixed`
    Fixed(Span),
    /// `3`
    Count(u64, Span),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnOp {
    Neg,
    Plus,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

/// Operators are kept flat: a chain of one precedence level is one node holding a list, so
/// no walk of the tree (evaluation, `Drop`, `Clone`, `PartialEq`, `Debug`) recurses once per
/// term, and the tree is only as deep as the brackets of the source (which the parser bounds).
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A number with its unit as written (`2.1e5 N*m/rad`).
    Number {
        value: f64,
        text: String,
        unit: Option<Unit>,
    },
    Name(Path),
    Call {
        func: Ident,
        args: Vec<Arg>,
    },
    /// `-x`, `- +x`: prefix operators on one operand, outermost first.
    Unary {
        ops: Vec<(UnOp, Span)>,
        operand: Box<Expr>,
    },
    /// `a + b - c` or `a * b / c`: left-associative operators of one precedence level,
    /// `((first op1 rest[0]) op2 rest[1]) ...`. Never mixes the two levels.
    Chain {
        first: Box<Expr>,
        rest: Vec<(BinOp, Expr)>,
    },
    /// `a ^ b ^ -c`: right-associative, `base ^ (e1 ^ (e2 ^ ...))`, each exponent with the
    /// prefix operators written before it (`-c` above: `^` binds tighter than the `-`).
    Power {
        base: Box<Expr>,
        exponents: Vec<Exponent>,
    },
    Paren(Box<Expr>),
    Tuple(Vec<Expr>),
    List(Vec<Expr>),
    /// `a .. b`
    Range(Box<Expr>, Box<Expr>),
    /// `x at t` and `x at t for d`
    At {
        value: Box<Expr>,
        time: Box<Expr>,
        duration: Option<Box<Expr>>,
    },
}

/// One exponent of a [`ExprKind::Power`] chain: `ops` apply to `value ^ (the rest)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Exponent {
    pub ops: Vec<(UnOp, Span)>,
    pub value: Expr,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    pub name: Option<Ident>,
    pub value: Expr,
}

/// A unit as written: `kg*m^2`, `N*m/rad`, `1/s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub factors: Vec<UnitFactor>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct UnitFactor {
    pub name: String,
    /// The exponent, negative for factors after `/`.
    pub exponent: i32,
    pub span: Span,
}

#[cfg(test)]
mod tests {
    /// An entry is allocated for every element and every property of a file: 272 bytes on a
    /// 64-bit target, where unboxed `design` values made it 344.
    #[cfg(target_pointer_width = "64")]
    #[test]
    fn an_entry_stays_small() {
        assert!(std::mem::size_of::<super::Entry>() <= 272);
    }
}
