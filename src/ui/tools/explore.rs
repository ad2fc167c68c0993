//! The Exploration tab's tools (pre-design, DOE, Monte Carlo, optimiser, inverse design):
//! which one and what its result is called.

/// Which tool is shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Pre-design.
    #[default]
    PreDesign,
    /// Design of experiments.
    Doe,
    /// Tolerance Monte Carlo.
    MonteCarlo,
    /// Trapezoid optimiser.
    Optimizer,
    /// Inverse slot design (SPEC §14).
    Inverse,
}

impl Tool {
    /// Every tool.
    pub const ALL: [Self; 5] = [
        Self::PreDesign,
        Self::Doe,
        Self::MonteCarlo,
        Self::Optimizer,
        Self::Inverse,
    ];

    /// Its name in the status bar ("Monte Carlo").
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::PreDesign => "pre-design",
            Self::Doe => "DOE",
            Self::MonteCarlo => "Monte Carlo",
            Self::Optimizer => "trapezoid optimiser",
            Self::Inverse => "inverse design",
        }
    }

    /// What its result is called in messages ("pre-design result").
    #[must_use]
    pub fn noun(self) -> &'static str {
        match self {
            Self::PreDesign => "pre-design result",
            Self::Doe => "DOE optimum",
            Self::MonteCarlo => "Monte Carlo result",
            Self::Optimizer => "optimiser result",
            Self::Inverse => "inverse design",
        }
    }
}

/// Most model evaluations of the trapezoid optimiser.
pub const OPTIMIZER_EVALUATIONS: usize = 300;
