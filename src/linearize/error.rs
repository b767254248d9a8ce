//! Why the electromechanical modes cannot be computed, and what they warn about: each with a
//! code `drivec explain` knows and a help line on the actual cause.

use crate::assemble::AssembleError;
use crate::modal::ModalError;
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum LinearError {
    /// The drive has no motor: there is nothing electrical to couple.
    NoMotor,
    /// No steady operating point to linearize at: the steady solver's reason.
    NoOperatingPoint(String),
    Assemble(AssembleError),
    /// The mechanics-only modes beside the coupled ones failed.
    Modal(ModalError),
    /// More states than the dense non-symmetric eigensolver takes.
    TooLarge {
        states: usize,
    },
    /// `B` (the inductances and the mass matrix) cannot be inverted: which part.
    Singular {
        what: String,
    },
    /// The eigensolver did not converge, or its eigenvectors are not independent.
    NoConvergence {
        what: String,
    },
}

/// The largest linearized system solved (a dense non-symmetric eigenproblem costs about
/// 10 n^3: 3,000 states take about a minute).
pub const MAX_STATES: usize = 3000;

impl LinearError {
    pub fn code(&self) -> &'static str {
        match self {
            LinearError::NoMotor => "E0456",
            LinearError::NoOperatingPoint(_) => "E0457",
            LinearError::Assemble(e) => e.code(),
            LinearError::Modal(e) => e.code(),
            LinearError::TooLarge { .. } | LinearError::Singular { .. } => "E0458",
            LinearError::NoConvergence { .. } => "E0459",
        }
    }

    pub fn hint(&self) -> String {
        match self {
            LinearError::NoMotor => {
                "the coupled modes linearize a motor with the mechanics: add a \
                 motor to the drive, or compute the mechanical modes alone (leave out `--motor` \
                 and the block's `motor = coupled`)"
                    .into()
            }
            LinearError::NoOperatingPoint(_) => "the modes are linearized at the steady operating \
                 point, where the drive turns as one body and the motors carry the load: check \
                 that the load torque stays below the motors' breakdown torque and that the drive \
                 turns freely as one body"
                .into(),
            LinearError::Assemble(_) => {
                "compute the coupled modes of a model without that part, or in another DOF set"
                    .into()
            }
            LinearError::Modal(e) => e.hint(),
            LinearError::TooLarge { .. } => format!(
                "the coupled modes are solved densely up to {MAX_STATES} states: use the \
                 torsional DOF set (`--dofs torsional`) or fewer shaft elements"
            ),
            LinearError::Singular { .. } => "every coordinate needs mass or inertia, and every \
                 motor positive inductances: check the part named above"
                .into(),
            LinearError::NoConvergence { .. } => "check the stiffnesses, inertias and motor \
                 values against their units: values that far apart leave the eigenproblem \
                 without a solution in double precision"
                .into(),
        }
    }
}

impl fmt::Display for LinearError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinearError::NoMotor => write!(
                f,
                "the drive has no motor: there are no electromechanical modes"
            ),
            LinearError::NoOperatingPoint(why) => {
                write!(f, "no steady operating point to linearize at: {why}")
            }
            LinearError::Assemble(e) => write!(f, "{e}"),
            LinearError::Modal(e) => write!(f, "{e}"),
            LinearError::TooLarge { states } => write!(
                f,
                "the linearized drive has {states} states, more than the {MAX_STATES} the dense eigensolver takes"
            ),
            LinearError::Singular { what } => {
                write!(f, "the linearized drive's mass and inductances are singular: {what}")
            }
            LinearError::NoConvergence { what } => {
                write!(f, "the coupled eigenproblem has no solution: {what}")
            }
        }
    }
}

impl std::error::Error for LinearError {}

impl From<AssembleError> for LinearError {
    fn from(e: AssembleError) -> LinearError {
        LinearError::Assemble(e)
    }
}

impl From<ModalError> for LinearError {
    fn from(e: ModalError) -> LinearError {
        LinearError::Modal(e)
    }
}

/// What the coupled modes warn about.
#[derive(Clone, Debug, PartialEq)]
pub enum LinearWarning {
    /// Eigenvalue sensitivities are not computed for drives whose planetary sets turn with
    /// their carriers in this DOF set (the second derivatives through the carrier angle).
    NoSensitivities { set: &'static str },
}

impl LinearWarning {
    pub fn code(&self) -> &'static str {
        "W0431"
    }

    pub fn hint(&self) -> String {
        "the torsional DOF set gives the coupled modes with their sensitivities".into()
    }
}

impl fmt::Display for LinearWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinearWarning::NoSensitivities { set } => write!(
                f,
                "the coupled modes' sensitivities are not computed in the {set} DOF set of a drive with planetary sets"
            ),
        }
    }
}
