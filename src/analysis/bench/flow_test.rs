//! The servo's speed gain and mixability predicted from a valve flow-gain test alone,
//! SPEC E16 (the source study's annex 1), beside the model's speed gain.

use super::data_check::{DataError, Table};
use super::measured::OpeningUnit;
use crate::analysis::statics::curves::{AnalysisError, curves_at};
use crate::analysis::statics::mixability::{Mixability, SpeedReference, mixability_of};
use crate::model::Servo;
use crate::model::valve_test::{FlowTestError, FlowTestPoint, FlowTestSpeed};

/// A valve flow-gain test: ports joined through a flowmeter (SI units except openings).
#[derive(Clone, Debug, PartialEq)]
pub struct FlowTest {
    /// File name or label.
    pub name: String,
    /// The file line of each row (for errors).
    pub line: Vec<usize>,
    /// Openings as written, strictly increasing.
    pub opening: Vec<f64>,
    /// Their unit.
    pub opening_unit: OpeningUnit,
    /// Flow through the flowmeter `Q_c` (m³/s), signed, > 0 for X > 0.
    pub flow_m3_s: Vec<f64>,
    /// Common port pressure `P_c` (Pa), when measured.
    pub port_pa: Option<Vec<f64>>,
    /// Valve supply pressure `P_v` (Pa), when measured.
    pub valve_supply_pa: Option<Vec<f64>>,
}

impl FlowTest {
    /// Openings in m for a stroke of `x_max_m`.
    #[must_use]
    pub fn opening_m(&self, x_max_m: f64) -> Vec<f64> {
        match self.opening_unit {
            OpeningUnit::Pct => self.opening.iter().map(|p| p / 100.0 * x_max_m).collect(),
            OpeningUnit::Mm => self.opening.iter().map(|mm| mm * 1e-3).collect(),
        }
    }

    /// Checks the fields built in code (the reader's checks): at least 2 rows, openings
    /// finite and strictly increasing, one line and one finite value of each field per
    /// opening.
    ///
    /// # Errors
    /// [`DataError`] naming the field, the row's value and what is allowed.
    pub fn validate(&self) -> Result<(), DataError> {
        let data = format!("flow test '{}'", self.name);
        let t = Table {
            data: &data,
            rows_field: "opening",
            rows: self.opening.len(),
        };
        t.at_least(2)?;
        let unit = match self.opening_unit {
            OpeningUnit::Mm => "mm",
            OpeningUnit::Pct => "%",
        };
        t.increasing("opening", &self.opening, 0.0, unit)?;
        t.one_per_row("line", self.line.len())?;
        t.finite("flow_m3_s", &self.flow_m3_s)?;
        if let Some(v) = &self.port_pa {
            t.finite("port_pa", v)?;
        }
        if let Some(v) = &self.valve_supply_pa {
            t.finite("valve_supply_pa", v)?;
        }
        Ok(())
    }

    /// Row `k` as a test point.
    #[must_use]
    pub fn point(&self, k: usize) -> FlowTestPoint {
        FlowTestPoint {
            flow_m3_s: self.flow_m3_s[k],
            port_pa: self.port_pa.as_ref().map(|v| v[k]),
            valve_supply_pa: self.valve_supply_pa.as_ref().map(|v| v[k]),
        }
    }
}

/// The speed gain predicted from the test, the model's at the same openings, and the
/// mixability of the prediction against the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedFromFlow {
    /// The test's name.
    pub name: String,
    /// Tested openings (m).
    pub opening_m: Vec<f64>,
    /// The same in % of x_max.
    pub opening_pct: Vec<f64>,
    /// Measured flow (m³/s).
    pub flow_m3_s: Vec<f64>,
    /// Each opening's prediction (speed, conductances, pressures used).
    pub points: Vec<FlowTestSpeed>,
    /// Predicted speed gain (m/s).
    pub speed_m_s: Vec<f64>,
    /// The model's speed gain at the same openings (m/s).
    pub model_speed_m_s: Vec<f64>,
    /// Mixability of the predicted speed gain against the reference.
    pub mixability: Mixability,
}

/// Why the prediction failed.
#[derive(Debug, thiserror::Error)]
pub enum SpeedFromFlowError {
    /// One row of the test gives no speed.
    #[error("{name}, line {line} (opening {opening}): {source}")]
    Point {
        /// The test's name.
        name: String,
        /// File line.
        line: usize,
        /// Opening as written.
        opening: f64,
        /// Why.
        source: FlowTestError,
    },
    /// The model's speed gain failed (not on a valid design).
    #[error(transparent)]
    Curves(#[from] AnalysisError),
    /// A test whose fields disagree or hold unusable values.
    #[error(transparent)]
    Data(#[from] DataError),
}

/// SPEC E16 at every tested opening with `servo`'s jack, seals, load and restriction;
/// mixability against `reference` with `tolerance_m_s`.
///
/// # Errors
/// [`SpeedFromFlowError::Point`] naming the line whose pressures pass no flow;
/// [`SpeedFromFlowError::Curves`] if the model's curve fails.
pub fn speed_from_flow(
    servo: &Servo,
    test: &FlowTest,
    reference: &SpeedReference,
    tolerance_m_s: f64,
) -> Result<SpeedFromFlow, SpeedFromFlowError> {
    test.validate()?;
    let x_max_m = servo.valve.x_max_m;
    let opening_m = test.opening_m(x_max_m);
    let opening_pct: Vec<f64> = opening_m.iter().map(|x| x / x_max_m * 100.0).collect();
    let points = (0..opening_m.len())
        .map(|k| {
            servo
                .speed_from_flow_test(&test.point(k))
                .map_err(|source| SpeedFromFlowError::Point {
                    name: test.name.clone(),
                    line: test.line.get(k).copied().unwrap_or(0),
                    opening: test.opening[k],
                    source,
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let speed_m_s: Vec<f64> = points.iter().map(|p| p.speed_m_s).collect();
    let model_speed_m_s = curves_at(servo, opening_m.clone())?.speed_m_s;
    let mixability = mixability_of(&opening_pct, &speed_m_s, reference, tolerance_m_s);
    Ok(SpeedFromFlow {
        name: test.name.clone(),
        opening_m,
        opening_pct,
        flow_m3_s: test.flow_m3_s.clone(),
        points,
        speed_m_s,
        model_speed_m_s,
        mixability,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::design::presets;

    /// The existing servo's model stand-in (the shipped reference is the a = 0.6 mm
    /// trapezoid).
    fn stand_in() -> SpeedReference {
        let d = presets::load("trapezoid-a0.6").unwrap();
        SpeedReference::from_design(
            &d,
            crate::analysis::statics::mixability::ReferenceKind::ModelStandIn,
            201,
        )
        .unwrap()
    }

    /// The model's own flow-gain test (ports shorted through the flowmeter) at `pct`.
    fn model_test(servo: &Servo, pct: &[f64], pressures: bool) -> FlowTest {
        let x = servo.valve.x_max_m;
        let shorted: Vec<_> = pct
            .iter()
            .map(|p| servo.bridge_at(p / 100.0 * x).solve_shorted(None).unwrap())
            .collect();
        FlowTest {
            name: "model".into(),
            line: (2..2 + pct.len()).collect(),
            opening: pct.to_vec(),
            opening_unit: OpeningUnit::Pct,
            flow_m3_s: shorted
                .iter()
                .map(crate::model::ShortedPorts::load_flow_m3_s)
                .collect(),
            port_pa: pressures.then(|| shorted.iter().map(|s| s.pm_pa).collect()),
            valve_supply_pa: pressures.then(|| shorted.iter().map(|s| s.ps_pa).collect()),
        }
    }

    /// E16 on flow-gain data the model itself computed gives the model's speed gain back
    /// at the turbulent openings (within 0.5 mm/s), with and without the pressures.
    #[test]
    fn the_models_own_flow_test_gives_its_speed_gain_back() {
        for preset in ["trapezoid-a0.8", "rectangular-1.38", "trapezoid-a0.6"] {
            let mut design = presets::load(preset).unwrap();
            // The flowmeter test is of the valve alone; the safety stage's clearance leak
            // is a separate path E16 does not see.
            design.backup = None;
            let servo = design.to_servo().unwrap();
            let pct: Vec<f64> = (0..=16)
                .map(|k| -100.0 + 12.5 * f64::from(k))
                .filter(|p: &f64| p.abs() >= 37.5)
                .collect();
            let reference = stand_in();
            for pressures in [true, false] {
                let test = model_test(&servo, &pct, pressures);
                let r = speed_from_flow(&servo, &test, &reference, 0.01).unwrap();
                for (k, p) in pct.iter().enumerate() {
                    let dv = (r.speed_m_s[k] - r.model_speed_m_s[k]) * 1e3;
                    assert!(
                        dv.abs() < 0.5,
                        "{preset}, pressures {pressures}, {p} %: {:.3} vs {:.3} mm/s",
                        r.speed_m_s[k] * 1e3,
                        r.model_speed_m_s[k] * 1e3
                    );
                }
            }
        }
    }

    /// A wrong prediction would show: the sign follows the flow, zero flow gives zero,
    /// and a stronger seal slows the servo at the same test.
    #[test]
    fn sign_zero_flow_and_friction() {
        let design = presets::default_design();
        let servo = design.to_servo().unwrap();
        let test = model_test(&servo, &[-80.0, 0.0, 80.0], false);
        let mut test0 = test.clone();
        test0.flow_m3_s[1] = 0.0;
        let reference = stand_in();
        let r = speed_from_flow(&servo, &test0, &reference, 0.01).unwrap();
        assert!(r.speed_m_s[0] < 0.0 && r.speed_m_s[2] > 0.0);
        assert_eq!(r.speed_m_s[1], 0.0);
        let mut stiff = servo;
        stiff.jack.friction_ext_n *= 3.0;
        let r2 = speed_from_flow(&stiff, &test0, &reference, 0.01).unwrap();
        assert!(r2.speed_m_s[2] < r.speed_m_s[2] - 1e-4);
        assert!((r2.speed_m_s[0] - r.speed_m_s[0]).abs() < 1e-12);
    }

    #[test]
    fn pressures_that_pass_no_flow_name_the_line() {
        let servo = presets::default_design().to_servo().unwrap();
        let mut test = model_test(&servo, &[50.0, 90.0], true);
        // P_c above P_v at the second row.
        test.port_pa.as_mut().unwrap()[1] = 40e5;
        let reference = stand_in();
        let e = speed_from_flow(&servo, &test, &reference, 0.01).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("line 3") && text.contains("opening 90"),
            "{text}"
        );
        assert!(text.contains("pressures out of order"), "{text}");
    }
}
