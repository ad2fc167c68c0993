//! Design exploration: pre-design and the trapezoid optimiser, inverse slot design,
//! design of experiments, tolerance Monte Carlo.

pub mod allocate;
pub mod doe;
pub mod importance;
pub mod inverse;
pub mod montecarlo;
pub mod predesign;
pub mod tolerances;

/// Why a search's candidate has no score. The search treats both as a rejected point,
/// but says which it was: a candidate that makes no valve is infeasible, a model that
/// failed on a valid one is a failure of the model, counted and reported as such.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Rejected {
    /// The candidate makes no valid design (its geometry or a range).
    #[error("it makes no valid design: {0}")]
    Invalid(#[from] crate::design::ValidationErrors),
    /// The model's solve failed on a valid candidate.
    #[error("the model's solve failed: {0}")]
    Solve(String),
}

/// What a search says of the candidates the model failed on: nothing when there were
/// none, else their count (they were rejected, not scored).
#[must_use]
pub fn solve_failures_note(n: usize) -> String {
    match n {
        0 => String::new(),
        1 => "; the model's solve failed on 1 candidate (rejected)".to_string(),
        n => format!("; the model's solve failed on {n} candidates (rejected)"),
    }
}

impl Rejected {
    /// The model's failure on a valid candidate.
    pub(crate) fn solve(e: impl std::fmt::Display) -> Self {
        Self::Solve(e.to_string())
    }
}
