//! Tolerance classes and the tolerance–cost model (SPEC §16, E18): each Monte Carlo
//! deviation is a manufacturing tolerance (allocatable, with a cost `A + B/t` within its
//! process capability `t_min ≤ t ≤ t_max`) or an uncertainty (not allocatable: C_q, λ_t,
//! the oil temperature). `t` is the deviation's half-width in the parameter's file unit:
//! the half-width of a uniform deviation, 3σ of a normal one, `min(3σ, limit)` of a
//! truncated normal one.

use std::fmt;
use std::str::FromStr;

use super::montecarlo::{Dist, Tolerance, default_tolerances};
use crate::design::Param;

/// What a deviation is (SPEC §16); the user can move a parameter between classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ToleranceClass {
    /// A manufacturing tolerance: the allocation may open or close it.
    Manufacturing,
    /// An uncertainty (material, operating condition): kept as it is.
    Uncertainty,
}

impl ToleranceClass {
    /// Its name in the tolerance file.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::Manufacturing => "manufacturing",
            Self::Uncertainty => "uncertainty",
        }
    }
}

/// A cost model out of range, named with its field and value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CostModelError {
    /// A field not given (for a parameter without a shipped cost).
    #[error("{field}: missing (a parameter without a shipped cost needs b, t_min and t_max)")]
    Missing {
        /// `a`, `b`, `t_min` or `t_max`.
        field: &'static str,
    },
    /// A field that is not finite.
    #[error("{field} = {value}: must be a finite number")]
    NotFinite {
        /// `a`, `b`, `t_min` or `t_max`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A negative `b`.
    #[error("b = {b}: must be ≥ 0")]
    NegativeB {
        /// Its value.
        b: f64,
    },
    /// A `t_min` not above 0.
    #[error("t_min = {t_min}: must be > 0")]
    TMin {
        /// Its value.
        t_min: f64,
    },
    /// A `t_max` below `t_min`.
    #[error("t_max = {t_max}: must be ≥ t_min = {t_min}")]
    TMax {
        /// Its value.
        t_max: f64,
        /// The `t_min` it must reach.
        t_min: f64,
    },
}

/// A tolerance set whose costs do not allow an allocation, named by the parameter's key.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ToleranceSetError {
    /// A manufacturing tolerance without a cost model.
    #[error(
        "[cost.\"{param}\"]: a manufacturing tolerance needs its cost \
         (a, b, t_min, t_max); this parameter has no shipped one"
    )]
    NoCost {
        /// The parameter.
        param: Param,
    },
    /// A cost model out of range.
    #[error("[cost.\"{param}\"] {error}")]
    Cost {
        /// The parameter.
        param: Param,
        /// What is wrong with its cost.
        error: CostModelError,
    },
}

/// The cost of one manufacturing tolerance, E18: `c(t) = a + b/t` in cost units, for
/// `t_min ≤ t ≤ t_max` (the process capability), `t` in the parameter's file unit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CostModel {
    /// Fixed cost A (cost units).
    pub a: f64,
    /// Cost coefficient B (cost units × file unit).
    pub b: f64,
    /// Tightest tolerance the process holds (file unit).
    pub t_min: f64,
    /// Widest tolerance the process gives (file unit).
    pub t_max: f64,
}

impl CostModel {
    /// E18: `a + b/t` (infinite at t = 0).
    #[must_use]
    pub fn cost(&self, t: f64) -> f64 {
        self.a + self.b / t
    }

    /// `t` held to the process capability.
    #[must_use]
    pub fn clamp(&self, t: f64) -> f64 {
        t.clamp(self.t_min, self.t_max)
    }

    /// Checks the numbers: finite, `b ≥ 0`, `0 < t_min ≤ t_max`.
    ///
    /// # Errors
    /// The first field out of range, named with its value.
    pub fn validate(&self) -> Result<(), CostModelError> {
        for (field, value) in [
            ("a", self.a),
            ("b", self.b),
            ("t_min", self.t_min),
            ("t_max", self.t_max),
        ] {
            if value.is_nan() {
                return Err(CostModelError::Missing { field });
            }
            if !value.is_finite() {
                return Err(CostModelError::NotFinite { field, value });
            }
        }
        if self.b < 0.0 {
            return Err(CostModelError::NegativeB { b: self.b });
        }
        if self.t_min <= 0.0 {
            return Err(CostModelError::TMin { t_min: self.t_min });
        }
        if self.t_max < self.t_min {
            return Err(CostModelError::TMax {
                t_max: self.t_max,
                t_min: self.t_min,
            });
        }
        Ok(())
    }
}

/// The shipped cost model of a parameter (SPEC §16) — ASSUMPTIONS, not figures of the
/// source study (`A = 0`, relative cost units): each overlap (µm) `B = 10`, t 1…20; each
/// edge radius (µm) `B = 5`, t 1…10; the diametral clearance (µm) `B = 8`, t 0.5…3; slot
/// widths (mm) `B = 0.06`, t 0.005…0.05; the restriction diameter (mm) `B = 0.04`,
/// t 0.005…0.05. `None`: the parameter is an uncertainty by default.
#[must_use]
pub fn shipped_cost(param: Param) -> Option<CostModel> {
    let c = |b, t_min, t_max| {
        Some(CostModel {
            a: 0.0,
            b,
            t_min,
            t_max,
        })
    };
    match param {
        Param::Overlap(_) => c(10.0, 1.0, 20.0),
        Param::Radius(_) => c(5.0, 1.0, 10.0),
        Param::ClearanceUm => c(8.0, 0.5, 3.0),
        Param::SmallBaseMm
        | Param::LargeBaseMm
        | Param::Chamber2SmallBaseMm
        | Param::Chamber2LargeBaseMm => c(0.06, 0.005, 0.05),
        Param::DiameterMm => c(0.04, 0.005, 0.05),
        _ => None,
    }
}

/// What every shown cost says of its origin.
pub const COST_ASSUMPTION: &str = "costs: the shipped tolerance–cost model (A + B/t, SPEC \
     §16 defaults), an assumption, not a figure of the source study";

impl Dist {
    /// The tolerance `t` of E18 (file unit): the half-width of a uniform deviation, 3σ
    /// of a normal one, `min(3σ, limit)` of a truncated normal one.
    #[must_use]
    pub fn half_width(&self) -> f64 {
        match *self {
            Self::Uniform { lo, hi } => 0.5 * (hi - lo),
            Self::Normal { sd } => 3.0 * sd,
            Self::TruncatedNormal { sd, limit } => (3.0 * sd).min(limit),
        }
    }

    /// The same shape with half-width `t`: every parameter times `t / half_width()`.
    /// A draw of the scaled distribution from the same random numbers is the draw of
    /// this one times that factor (the common random numbers of the allocation). A
    /// distribution of zero width stays as it is.
    #[must_use]
    pub fn with_half_width(&self, t: f64) -> Self {
        let w = self.half_width();
        if w <= 0.0 {
            return *self;
        }
        let f = t / w;
        match *self {
            Self::Uniform { lo, hi } => Self::Uniform {
                lo: lo * f,
                hi: hi * f,
            },
            Self::Normal { sd } => Self::Normal { sd: sd * f },
            Self::TruncatedNormal { sd, limit } => Self::TruncatedNormal {
                sd: sd * f,
                limit: limit * f,
            },
        }
    }
}

impl Dist {
    /// Every parameter to ten significant digits (what a tolerance file shows).
    #[must_use]
    pub fn rounded(&self) -> Self {
        let r = |v: f64| crate::units::format_sig(v, 10).parse().unwrap_or(v);
        match *self {
            Self::Uniform { lo, hi } => Self::Uniform {
                lo: r(lo),
                hi: r(hi),
            },
            Self::Normal { sd } => Self::Normal { sd: r(sd) },
            Self::TruncatedNormal { sd, limit } => Self::TruncatedNormal {
                sd: r(sd),
                limit: r(limit),
            },
        }
    }
}

impl fmt::Display for Dist {
    /// The file and `--tolerance` syntax: `uniform:LO,HI`, `normal:SD`, `tnormal:SD,LIMIT`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Uniform { lo, hi } => write!(f, "uniform:{lo},{hi}"),
            Self::Normal { sd } => write!(f, "normal:{sd}"),
            Self::TruncatedNormal { sd, limit } => write!(f, "tnormal:{sd},{limit}"),
        }
    }
}

/// The forms a deviation is written in, for the errors.
const DIST_EXPECTED: &str =
    "expected uniform:LO,HI (LO ≤ HI) | normal:SD (SD ≥ 0) | tnormal:SD,LIMIT (≥ 0)";

/// A deviation's text that is none of its forms, quoted in the message.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DistError {
    /// Not `KIND:VALUES`, an unknown kind, the wrong count of values or a value out of
    /// range.
    #[error("'{text}': {DIST_EXPECTED}")]
    Form {
        /// The text given.
        text: String,
    },
    /// A value that is not a number.
    #[error("'{text}': the values must be numbers; {DIST_EXPECTED}")]
    NotNumbers {
        /// The text given.
        text: String,
    },
    /// A value that is not finite.
    #[error("'{text}': the values must be finite; {DIST_EXPECTED}")]
    NotFinite {
        /// The text given.
        text: String,
    },
}

impl FromStr for Dist {
    type Err = DistError;

    /// Reads `uniform:LO,HI` (LO ≤ HI), `normal:SD` (SD ≥ 0), `tnormal:SD,LIMIT` (both ≥ 0).
    fn from_str(s: &str) -> Result<Self, DistError> {
        let text = || s.to_string();
        let (kind, values) = s
            .split_once(':')
            .ok_or_else(|| DistError::Form { text: text() })?;
        let v: Vec<f64> = values
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| DistError::NotNumbers { text: text() })?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(DistError::NotFinite { text: text() });
        }
        match (kind.trim(), v.as_slice()) {
            ("uniform", [lo, hi]) if lo <= hi => Ok(Self::Uniform { lo: *lo, hi: *hi }),
            ("normal", [sd]) if *sd >= 0.0 => Ok(Self::Normal { sd: *sd }),
            ("tnormal", [sd, limit]) if *sd >= 0.0 && *limit >= 0.0 => Ok(Self::TruncatedNormal {
                sd: *sd,
                limit: *limit,
            }),
            _ => Err(DistError::Form { text: text() }),
        }
    }
}

/// One deviation with its class and, for a manufacturing tolerance, its cost.
#[derive(Clone, Debug, PartialEq)]
pub struct ToleranceEntry {
    /// The parameter and its deviation.
    pub tolerance: Tolerance,
    /// Manufacturing tolerance or uncertainty.
    pub class: ToleranceClass,
    /// The cost model; given for every manufacturing tolerance.
    pub cost: Option<CostModel>,
}

impl ToleranceEntry {
    /// The entry with the shipped class and cost of its parameter.
    #[must_use]
    pub fn shipped(tolerance: Tolerance) -> Self {
        let cost = shipped_cost(tolerance.param);
        Self {
            class: if cost.is_some() {
                ToleranceClass::Manufacturing
            } else {
                ToleranceClass::Uncertainty
            },
            cost,
            tolerance,
        }
    }

    /// Its tolerance `t` (file unit).
    #[must_use]
    pub fn t(&self) -> f64 {
        self.tolerance.dist.half_width()
    }

    /// The cost model when the entry is a manufacturing tolerance.
    #[must_use]
    pub fn manufacturing_cost(&self) -> Option<&CostModel> {
        match self.class {
            ToleranceClass::Manufacturing => self.cost.as_ref(),
            ToleranceClass::Uncertainty => None,
        }
    }
}

/// The tolerances of a Monte Carlo with their classes and costs (the tolerance file).
#[derive(Clone, Debug, PartialEq)]
pub struct ToleranceSet {
    /// One entry per toleranced parameter, in file order.
    pub entries: Vec<ToleranceEntry>,
}

impl Default for ToleranceSet {
    /// The Monte Carlo's default tolerances with the shipped classes and costs.
    fn default() -> Self {
        Self {
            entries: default_tolerances()
                .into_iter()
                .map(ToleranceEntry::shipped)
                .collect(),
        }
    }
}

impl ToleranceSet {
    /// The deviations, for [`super::montecarlo::McOptions::tolerances`].
    #[must_use]
    pub fn tolerances(&self) -> Vec<Tolerance> {
        self.entries.iter().map(|e| e.tolerance.clone()).collect()
    }

    /// Replaces the deviation of `tolerance.param`, or adds it with the shipped class.
    pub fn set(&mut self, tolerance: Tolerance) {
        match self
            .entries
            .iter_mut()
            .find(|e| e.tolerance.param == tolerance.param)
        {
            Some(e) => e.tolerance = tolerance,
            None => self.entries.push(ToleranceEntry::shipped(tolerance)),
        }
    }

    /// E18 summed over the manufacturing tolerances: `Σ a_i + b_i / t_i` (cost units).
    #[must_use]
    pub fn cost(&self) -> f64 {
        self.entries
            .iter()
            .filter_map(|e| e.manufacturing_cost().map(|c| c.cost(e.t())))
            .sum()
    }

    /// Checks that every manufacturing tolerance has a valid cost model.
    ///
    /// # Errors
    /// The first entry that does not, named by its key.
    pub fn validate(&self) -> Result<(), ToleranceSetError> {
        for e in &self.entries {
            let param = e.tolerance.param;
            match (e.class, &e.cost) {
                (ToleranceClass::Manufacturing, None) => {
                    return Err(ToleranceSetError::NoCost { param });
                }
                (_, Some(c)) => c
                    .validate()
                    .map_err(|error| ToleranceSetError::Cost { param, error })?,
                (ToleranceClass::Uncertainty, None) => {}
            }
        }
        Ok(())
    }
}
