//! What a command fails with: an error and the exit code it maps to (2 for bad input,
//! 1 for anything else), and the conversions of the readers' and the workflow's errors.

use crate::analysis;

/// An error with the exit code it maps to: 2 for bad input, 1 for anything else. The
/// readers' and the validation's errors convert to code 2 with `?`; what else is bad
/// input is said with [`input`], everything else with [`internal`].
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// What went wrong.
    pub error: anyhow::Error,
}

/// Bad input: exit code 2.
pub fn input(error: impl Into<anyhow::Error>) -> Failure {
    Failure {
        code: 2,
        error: error.into(),
    }
}

/// Anything else: exit code 1.
pub fn internal(error: impl Into<anyhow::Error>) -> Failure {
    Failure {
        code: 1,
        error: error.into(),
    }
}

macro_rules! bad_input {
    ($($t:ty),* $(,)?) => {
        $(impl From<$t> for Failure {
            fn from(e: $t) -> Self {
                input(e)
            }
        })*
    };
}

bad_input!(
    crate::io::ReadError,
    crate::io::design::DesignLoadError,
    crate::io::reference::ReferenceError,
    crate::io::templates::TemplateLoadError,
    crate::io::table::CsvError,
    crate::io::limits::LimitsError,
    crate::design::ValidationErrors,
    crate::design::DesignError,
);

impl From<analysis::EvaluateError> for Failure {
    fn from(e: analysis::EvaluateError) -> Self {
        match e {
            analysis::EvaluateError::Invalid(v) => input(v),
            other => internal(other),
        }
    }
}
