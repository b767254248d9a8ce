//! Why `drivec modes` fails, and what it warns about: each with a code `drivec explain`
//! knows, a message that names the drive's parts (built with the names when it is raised) and
//! a help line on the actual cause.

use super::DENSE_MAX;
use crate::assemble::AssembleError;
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum ModalError {
    Assemble(AssembleError),
    /// The mass matrix is not positive definite at a coordinate that has no inertia of its
    /// own: "`hub` (tilt_z)".
    MassSingular {
        coordinate: String,
    },
    /// A matrix cannot be factored at `failed`: the mass matrix's diagonal spans `ratio`,
    /// beyond what double precision resolves, with its largest entry at `largest`.
    MassRange {
        failed: String,
        largest: String,
        ratio: f64,
    },
    /// A stiffness over an inertia beyond the largest double (the frequency squared of the
    /// coordinate overflows).
    Overflow {
        coordinate: String,
    },
    TooLarge {
        dofs: usize,
    },
    /// The dense symmetric eigensolver did not converge.
    NoConvergence,
    /// Shift-invert Lanczos did not converge on `count` modes within a subspace of `dim`
    /// (of a system of `dofs` coordinates).
    LanczosStalled {
        count: usize,
        dim: usize,
        dofs: usize,
    },
    /// `K - sigma M` is not positive definite (sparse solver).
    ShiftNotDefinite,
    /// Mode `mode`'s `what` (its energy shares, its sensitivities) is not a finite number;
    /// its shape peaks at `coordinate`.
    NotFinite {
        mode: usize,
        what: &'static str,
        coordinate: String,
    },
}

impl ModalError {
    pub fn code(&self) -> &'static str {
        match self {
            ModalError::Assemble(_) => "E0450",
            ModalError::MassSingular { .. }
            | ModalError::MassRange { .. }
            | ModalError::ShiftNotDefinite => "E0451",
            ModalError::Overflow { .. } => "E0452",
            ModalError::TooLarge { .. } => "E0453",
            ModalError::NoConvergence | ModalError::LanczosStalled { .. } => "E0454",
            ModalError::NotFinite { .. } => "E0455",
        }
    }

    /// What to do about it.
    pub fn hint(&self) -> String {
        match self {
            ModalError::Assemble(_) => {
                "compute the modes of a model without that part, or in another DOF set (`--dofs`)"
                    .into()
            }
            ModalError::MassSingular { coordinate } => format!(
                "give {coordinate} an inertia along that axis (a `rigid` element's `mass` or \
                 `inertia_y`/`inertia_z`), or use a DOF set that does not keep it"
            ),
            ModalError::MassRange { largest, .. } => format!(
                "check the inertia at {largest} against its unit: a part that heavy does not \
                 move in the modes; fasten it to the ground with a stiff spring instead"
            ),
            ModalError::ShiftNotDefinite => "check the inertias and stiffnesses against their \
                 units: values more than 1e15 apart leave the matrices singular to rounding"
                .into(),
            ModalError::Overflow { coordinate } => {
                format!("check the stiffnesses at {coordinate} and its inertia against their units")
            }
            ModalError::TooLarge { dofs } => format!(
                "ask for at most {} modes (`--count`), so the sparse solver is used",
                dofs.saturating_sub(1) / 3
            ),
            ModalError::NoConvergence => {
                "check the stiffnesses and inertias against their units: values that far apart \
                 leave the eigenproblem without a solution in double precision"
                    .into()
            }
            ModalError::LanczosStalled { count, dofs, .. } => format!(
                "the sparse solver finds one mode of each frequency, and equal frequencies \
                 (a round shaft bends alike in y and z, identical parallel branches) hide the \
                 others: ask for fewer than {count} modes, or for at least {} (`--count`), \
                 which the dense solver computes",
                dofs.div_ceil(3)
            ),
            ModalError::NotFinite { coordinate, .. } => {
                format!("check the inertia and the stiffnesses at {coordinate} against their units")
            }
        }
    }
}

impl fmt::Display for ModalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModalError::Assemble(e) => write!(f, "{e}"),
            ModalError::MassSingular { coordinate } => write!(
                f,
                "the mass matrix is singular: {coordinate} has no inertia"
            ),
            ModalError::MassRange {
                failed,
                largest,
                ratio,
            } => write!(
                f,
                "the mass matrix cannot be factored at {failed}: the inertias span {ratio:.1e} \
                 (the largest at {largest}), beyond the 1e15 that double precision resolves"
            ),
            ModalError::ShiftNotDefinite => write!(
                f,
                "the sparse eigensolver cannot factor K + M: it is singular to rounding"
            ),
            ModalError::Overflow { coordinate } => write!(
                f,
                "the stiffness at {coordinate} over its inertia is beyond the largest number"
            ),
            ModalError::TooLarge { dofs } => write!(
                f,
                "{dofs} coordinates are above the dense solver's limit of {DENSE_MAX}, which \
                 it needs when a third of the modes or more are asked for"
            ),
            ModalError::NoConvergence => write!(f, "the dense eigensolver did not converge"),
            ModalError::LanczosStalled { count, dim, .. } => write!(
                f,
                "the sparse eigensolver did not converge on {count} modes within a subspace \
                 of {dim}"
            ),
            ModalError::NotFinite {
                mode,
                what,
                coordinate,
            } => write!(
                f,
                "the {what} of mode {mode} are not finite numbers (its shape peaks at \
                 {coordinate})"
            ),
        }
    }
}

impl std::error::Error for ModalError {}

impl From<AssembleError> for ModalError {
    fn from(e: AssembleError) -> ModalError {
        ModalError::Assemble(e)
    }
}

/// What `modes` computed but the numbers cannot fully carry.
#[derive(Clone, Debug, PartialEq)]
pub enum ModalWarning {
    /// Rounding reaches these modes (1-based): `worst` by `error` relative in frequency. The
    /// cause is `coordinate`, whose stiffness (mostly `element`'s) over its inertia is `ratio`
    /// times the worst mode's eigenvalue.
    Inaccurate {
        modes: Vec<usize>,
        worst: usize,
        frequency: f64,
        error: f64,
        coordinate: String,
        element: String,
        ratio: f64,
    },
}

impl ModalWarning {
    pub fn code(&self) -> &'static str {
        match self {
            ModalWarning::Inaccurate { .. } => "W0430",
        }
    }

    pub fn hint(&self) -> String {
        match self {
            ModalWarning::Inaccurate {
                coordinate,
                element,
                ..
            } => format!(
                "check the stiffness of `{element}` and the inertia at {coordinate} against their \
                 units: a part that stiff or that light moves as one with its neighbours; give it \
                 its real value, or join it to them"
            ),
        }
    }
}

/// "mode 2", "modes 2, 3 and 5".
fn mode_list(modes: &[usize]) -> String {
    let words: Vec<String> = modes.iter().map(usize::to_string).collect();
    match words.split_last() {
        Some((last, [])) => format!("mode {last}"),
        Some((last, rest)) => format!("modes {} and {last}", rest.join(", ")),
        None => "no mode".into(),
    }
}

impl fmt::Display for ModalWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModalWarning::Inaccurate {
                modes,
                worst,
                frequency,
                error,
                coordinate,
                element,
                ratio,
            } => {
                let size = if *error >= 0.5 {
                    "is lost to rounding (its estimated error exceeds half its value)".to_string()
                } else {
                    format!("is uncertain by {error:.1e} of its value")
                };
                write!(
                    f,
                    "the frequency of mode {worst} ({frequency:.4} Hz) {size}: the stiffness at \
                     {coordinate}, mostly from `{element}`, over its inertia is {ratio:.1e} \
                     times the mode's eigenvalue, and its rounding reaches the mode"
                )?;
                if modes.len() > 1 {
                    write!(f, " ({} by more than 1e-6)", mode_list(modes))?;
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every failure and warning has a documented code, a message that names coordinates by
    /// node name (never by index) and ends in a full sentence, and a help line.
    #[test]
    fn every_failure_has_a_code_a_named_cause_and_a_help_line() {
        let at = "`rotor` (torsion)".to_string();
        let errors = [
            ModalError::Assemble(AssembleError::NotYet {
                what: "load `fan` on a node without a torsion coordinate".into(),
            }),
            ModalError::MassSingular {
                coordinate: at.clone(),
            },
            ModalError::MassRange {
                failed: at.clone(),
                largest: "`drum` (torsion)".into(),
                ratio: 1e300,
            },
            ModalError::ShiftNotDefinite,
            ModalError::Overflow {
                coordinate: at.clone(),
            },
            ModalError::TooLarge { dofs: 6006 },
            ModalError::NoConvergence,
            ModalError::LanczosStalled {
                count: 10,
                dim: 400,
                dofs: 2005,
            },
            ModalError::NotFinite {
                mode: 2,
                what: "sensitivities",
                coordinate: at.clone(),
            },
        ];
        let warning = ModalWarning::Inaccurate {
            modes: vec![2, 3],
            worst: 2,
            frequency: 3.27,
            error: 2.9e-5,
            coordinate: at,
            element: "m12".into(),
            ratio: 1e18,
        };
        let mut compared = 0;
        let texts = errors
            .iter()
            .map(|e| (e.code(), e.to_string(), e.hint()))
            .chain([(warning.code(), warning.to_string(), warning.hint())]);
        for (code, message, hint) in texts {
            assert!(crate::codes::lookup(code).is_some(), "{code} is documented");
            assert!(
                !message.contains("node 0") && !message.ends_with(' '),
                "{message}"
            );
            assert!(hint.len() > 20 && !hint.ends_with(' '), "{code}: {hint}");
            compared += 1;
        }
        assert_eq!(compared, 10);
        assert!(warning
            .to_string()
            .contains("(modes 2 and 3 by more than 1e-6)"));
    }
}
