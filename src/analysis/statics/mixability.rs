//! Mixability (SPEC §8): the new servo's speed gain against the existing servo's,
//! `|v_new − v_ref| < 10 mm/s` at every opening, both directions.

use crate::analysis::statics::curves::CurveSet;

/// Where a reference speed-gain curve comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceKind {
    /// Computed from a design standing in for the existing servo until measured data
    /// exists (SPEC §8). Always labelled as a model stand-in, never as measured.
    ModelStandIn,
    /// Computed from a design chosen by the user.
    Design,
    /// Measured on the existing servo, imported from CSV.
    Measured,
}

impl ReferenceKind {
    /// Its key in JSON (`model_stand_in`, `design`, `measured`).
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::ModelStandIn => "model_stand_in",
            Self::Design => "design",
            Self::Measured => "measured",
        }
    }

    /// Short label for reports and legends.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::ModelStandIn => "model stand-in (not measured)",
            Self::Design => "computed from a design",
            Self::Measured => "measured",
        }
    }
}

/// Why a design gives no reference curve.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceDesignError {
    /// Its values make no valve (each key, value and range named).
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    /// Its curves cannot be computed.
    #[error(transparent)]
    Curves(#[from] crate::analysis::statics::curves::AnalysisError),
}

/// A reference speed-gain curve: speed vs opening %.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedReference {
    /// Name shown in legends, e.g. the design name or the CSV file name.
    pub name: String,
    /// Origin of the data.
    pub kind: ReferenceKind,
    /// Opening in % of x_max, strictly increasing.
    pub opening_pct: Vec<f64>,
    /// Speed (m/s), positive extension.
    pub speed_m_s: Vec<f64>,
}

impl SpeedReference {
    /// The speed gain of `design` computed by the model on `points` openings, named after
    /// the design.
    ///
    /// # Errors
    /// [`ReferenceDesignError`]: why the design cannot be computed (invalid values, a
    /// failed solve).
    pub fn from_design(
        design: &crate::design::Design,
        kind: ReferenceKind,
        points: usize,
    ) -> Result<Self, ReferenceDesignError> {
        let servo = design.to_servo()?;
        let curves = crate::analysis::statics::curves::static_curves(&servo, points)?;
        Ok(Self::from_curves(design.name.clone(), kind, &curves))
    }

    /// The reference computed from a curve set.
    #[must_use]
    pub fn from_curves(name: impl Into<String>, kind: ReferenceKind, curves: &CurveSet) -> Self {
        Self {
            name: name.into(),
            kind,
            opening_pct: curves.opening_pct.clone(),
            speed_m_s: curves.speed_m_s.clone(),
        }
    }

    /// Linear interpolation at `opening_pct`; `None` outside the reference's range.
    #[must_use]
    pub fn speed_at(&self, opening_pct: f64) -> Option<f64> {
        crate::numerics::line::interpolate(&self.opening_pct, &self.speed_m_s, opening_pct)
    }
}

/// Result of the mixability comparison on the new design's grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Mixability {
    /// Allowed |Δv| (m/s), strict bound (SPEC §8: 10 mm/s).
    pub tolerance_m_s: f64,
    /// `v_new − v_ref` at each grid opening (m/s); `None` where the reference has no data.
    pub dv_m_s: Vec<Option<f64>>,
    /// Largest |Δv| (m/s).
    pub max_abs_dv_m_s: f64,
    /// Opening of the largest |Δv| (% of x_max).
    pub at_opening_pct: f64,
    /// Every compared opening within tolerance.
    pub pass: bool,
    /// Grid openings compared.
    pub compared_points: usize,
}

impl Mixability {
    /// True where the opening at index `k` fails.
    #[must_use]
    pub fn fails_at(&self, k: usize) -> bool {
        self.dv_m_s
            .get(k)
            .copied()
            .flatten()
            .is_some_and(|dv| dv.abs() >= self.tolerance_m_s)
    }
}

/// Compares the speed gain of `curves` with `reference` at each grid opening (matched by
/// opening %, since both servos are driven through the same lever travel).
#[must_use]
pub fn mixability(curves: &CurveSet, reference: &SpeedReference, tolerance_m_s: f64) -> Mixability {
    mixability_of(
        &curves.opening_pct,
        &curves.speed_m_s,
        reference,
        tolerance_m_s,
    )
}

/// [`mixability`] of any speed gain `speed_m_s` at openings `opening_pct` (e.g. the one
/// predicted from a valve test, SPEC E16).
#[must_use]
pub fn mixability_of(
    opening_pct: &[f64],
    speed_m_s: &[f64],
    reference: &SpeedReference,
    tolerance_m_s: f64,
) -> Mixability {
    let dv_m_s: Vec<Option<f64>> = opening_pct
        .iter()
        .zip(speed_m_s)
        .map(|(&pct, &v)| reference.speed_at(pct).map(|v_ref| v - v_ref))
        .collect();
    let mut max_abs = 0.0;
    let mut at = 0.0;
    let mut compared = 0;
    for (k, dv) in dv_m_s.iter().enumerate() {
        if let Some(dv) = dv {
            compared += 1;
            if dv.abs() > max_abs {
                max_abs = dv.abs();
                at = opening_pct[k];
            }
        }
    }
    Mixability {
        tolerance_m_s,
        pass: compared > 0 && max_abs < tolerance_m_s,
        dv_m_s,
        max_abs_dv_m_s: max_abs,
        at_opening_pct: at,
        compared_points: compared,
    }
}
