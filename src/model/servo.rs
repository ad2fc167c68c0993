//! One servo body (fluid, supply, valve, restriction, jack, lever) and its two-stage
//! valve's back-up stage: the data every model of the crate reads, and its bridge.

use super::bridge::Bridge;
use super::fluid::Fluid;
use super::jack::Jack;
use super::orifice::{ArmCoeffs, Valve};
use super::restriction::{self, Restriction};

/// One servo body: fluid, supply, valve, restriction, jack and lever. Everything the
/// quasi-static model needs, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Hydraulic fluid.
    pub fluid: Fluid,
    /// Supply pressure `P` upstream of the restriction (Pa, gauge).
    pub supply_pa: f64,
    /// Return pressure `R` (Pa, gauge).
    pub return_pa: f64,
    /// Metering valve.
    pub valve: Valve,
    /// Flow-limiting restriction; `None` when switched off (then `Ps = P`).
    pub restriction: Option<Restriction>,
    /// Jack (one body).
    pub jack: Jack,
    /// Lever ratio `G`: lever input = `G` × spool opening.
    pub lever_ratio: f64,
    /// The back-up (safety) stage of a two-stage valve; `None`: a single-stage valve.
    pub backup: Option<BackupStage>,
}

/// The back-up (safety) stage of a two-stage valve, SPEC §13 (E14): the back-up spool,
/// in which the main spool meters, meters itself in the sleeve, held centred by a spring
/// box. Same fluid and flow constants (C_q, λ_t) as the primary stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BackupStage {
    /// The back-up spool's edges in the sleeve: their slots, overlaps, radii and
    /// clearance (`x_max_m` is the back-up spool's stroke `Y_max`).
    pub valve: Valve,
    /// Spring box preload (N).
    pub spring_preload_n: f64,
    /// Spring box rate (N/m).
    pub spring_rate_n_m: f64,
}

impl BackupStage {
    /// Stroke of the back-up spool in the sleeve, `±Y_max` (m).
    #[must_use]
    pub fn stroke_m(&self) -> f64 {
        self.valve.x_max_m
    }

    /// The spring box force holding the back-up spool at displacement `Y` (N): zero at
    /// rest, `preload + rate·|Y|` once moved (the pilot force at the spool).
    #[must_use]
    pub fn spring_force_n(&self, y_m: f64) -> f64 {
        if y_m == 0.0 {
            0.0
        } else {
            self.spring_preload_n + self.spring_rate_n_m * y_m.abs()
        }
    }
}

impl Servo {
    /// The bridge (edge and restriction coefficients) at spool opening `X` (m), in
    /// nominal operation: the back-up spool at rest (`Y = 0`), so a safety stage only
    /// adds its (covered, clearance) leakage.
    #[must_use]
    pub fn bridge_at(&self, spool_opening_m: f64) -> Bridge {
        self.two_stage_bridge_at(spool_opening_m, 0.0)
    }

    /// The bridge with the main spool at `X_main` and the back-up spool at `Y` in the
    /// sleeve, SPEC E14: each arm is the primary edge at `X_main − Y` in parallel with the
    /// safety edge at `Y` (no safety edge without a back-up stage, where `Y` is ignored).
    #[must_use]
    pub fn two_stage_bridge_at(&self, main_spool_m: f64, backup_m: f64) -> Bridge {
        let edges = match &self.backup {
            Some(b) => {
                let primary = self
                    .valve
                    .bridge_coeffs(main_spool_m - backup_m, &self.fluid);
                let safety = b.valve.bridge_coeffs(backup_m, &self.fluid);
                std::array::from_fn(|i| ArmCoeffs {
                    primary: primary[i],
                    safety: Some(safety[i]),
                })
            }
            None => self
                .valve
                .bridge_coeffs(main_spool_m, &self.fluid)
                .map(ArmCoeffs::single),
        };
        Bridge {
            edges,
            restriction: self
                .restriction
                .map(|r| r.coeffs(r.cq, self.valve.lambda_t, &self.fluid)),
            supply_pa: self.supply_pa,
            return_pa: self.return_pa,
            density_kg_m3: self.fluid.density_kg_m3,
        }
    }
}

impl Servo {
    /// The seized-spool consumption of this servo by the closed formula (m³/s), SPEC §10,
    /// with the restriction's own `C_q`.
    #[must_use]
    pub fn seized_consumption_closed_m3_s(&self) -> f64 {
        restriction::seized_consumption_two_cq_m3_s(
            self.valve.cq,
            self.valve.full_open_areas_m2(),
            self.restriction.map(|r| (r.area_m2(), r.cq)),
            self.supply_pa - self.return_pa,
            self.fluid.density_kg_m3,
        )
    }
}
