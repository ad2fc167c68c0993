//! `valve-designer compare` (SPEC §17): two designs side by side, as text for a design
//! review or JSON with fixed keys; the window's Compare view and the recording's review
//! document use the same text.

use std::fmt::Write as _;

use serde::Serialize;

use super::Directions;
use crate::analysis::compare::{Comparison, LargestDifference, ParameterChange, Side};
use crate::units::{m_s_to_mm_s, m_to_um, m3_s_to_l_min, pa_to_bar};

/// One side's review figures, one body, engineering units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SideReport {
    /// Design name.
    pub design: String,
    /// Slot geometries to make (2 for an adapted valve).
    pub slot_geometries: usize,
    /// No-load speeds at full opening (mm/s).
    pub no_load_speed_mm_s: Directions,
    /// `|v_ext| − |v_ret|` (mm/s).
    pub speed_symmetry_mm_s: f64,
    /// Rest force at null, `P1·S1 − P2·S2` at X = 0, ports blocked (N).
    pub rest_force_at_null_n: f64,
    /// Zero-force opening (µm); `null` if none over the stroke.
    pub zero_force_opening_um: Option<f64>,
    /// Why its zero-force opening could not be found although the force changes sign
    /// (the refining solve failed); absent from the JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zero_force_opening_error: Option<String>,
    /// Largest internal leakage (L/min).
    pub max_leakage_l_min: f64,
    /// Seized-spool consumption, closed formula (L/min).
    pub seized_consumption_l_min: f64,
    /// Items of the sheet that pass.
    pub sheet_pass: usize,
    /// Items of the sheet computed.
    pub sheet_computed: usize,
}

impl SideReport {
    fn new(s: &Side) -> Self {
        let f = s.figures();
        let (pass, computed) = s.passes();
        Self {
            design: s.design.name.clone(),
            slot_geometries: s.slot_geometries(),
            no_load_speed_mm_s: Directions {
                extension: m_s_to_mm_s(f.no_load_speed_extension_m_s),
                retraction: m_s_to_mm_s(f.no_load_speed_retraction_m_s),
            },
            speed_symmetry_mm_s: m_s_to_mm_s(s.speed_symmetry_m_s()),
            rest_force_at_null_n: f.rest_force_n,
            zero_force_opening_um: f.zero_force_opening_m.map(m_to_um),
            zero_force_opening_error: f.zero_force_opening_error.as_ref().map(ToString::to_string),
            max_leakage_l_min: m3_s_to_l_min(f.max_leakage_m3_s),
            seized_consumption_l_min: m3_s_to_l_min(f.seized_consumption_m3_s),
            sheet_pass: pass,
            sheet_computed: computed,
        }
    }
}

/// One sheet item on both sides.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ItemRow {
    /// Stable id.
    pub id: &'static str,
    /// Item text.
    pub item: String,
    /// Unit of the values.
    pub unit: &'static str,
    /// A's value (`null`: not computed or not on A's sheet).
    pub a_value: Option<f64>,
    /// B's value.
    pub b_value: Option<f64>,
    /// A's verdict (`PASS`, `FAIL`, `not computed`, or `—` when not on its sheet).
    pub a_verdict: &'static str,
    /// B's verdict.
    pub b_verdict: &'static str,
    /// `B − A` when both are computed.
    pub change: Option<f64>,
    /// The reading in force (SPEC §18; the same limits on both sides).
    pub reading: String,
}

/// A curve's largest difference, engineering units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Difference {
    /// `B − A` where |B − A| is largest.
    pub difference: f64,
    /// That opening (% of x_max).
    pub at_opening_pct: f64,
}

impl Difference {
    fn new(d: LargestDifference, scale: impl Fn(f64) -> f64) -> Self {
        Self {
            difference: scale(d.difference),
            at_opening_pct: d.at_opening_pct,
        }
    }
}

/// The largest difference of each curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Differences {
    /// Speed gain at the design load (mm/s).
    pub speed_mm_s: Difference,
    /// Load flow, ports shorted (L/min).
    pub flow_l_min: Difference,
    /// ΔP = P1 − P2, ports blocked (bar).
    pub dp_bar: Difference,
    /// Internal leakage (L/min).
    pub leakage_l_min: Difference,
}

/// The comparison's report: fixed keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareReport {
    /// Design A.
    pub a: SideReport,
    /// Design B.
    pub b: SideReport,
    /// The numeric parameters that differ (file keys and units).
    pub parameters: Vec<ParameterChange>,
    /// Both sheets, item by item.
    pub sheet: Vec<ItemRow>,
    /// The curves' largest differences `B − A`.
    pub largest_difference: Differences,
}

impl CompareReport {
    /// The report of `c`.
    #[must_use]
    pub fn new(c: &Comparison) -> Self {
        let verdict =
            |i: Option<&crate::analysis::spec::SpecItem>| i.map_or("—", |i| i.verdict.badge());
        Self {
            a: SideReport::new(&c.a),
            b: SideReport::new(&c.b),
            parameters: c.parameters.clone(),
            sheet: c
                .sheet
                .iter()
                .map(|i| ItemRow {
                    id: i.id,
                    item: i.item.clone(),
                    unit: i.unit,
                    a_value: i.a.as_ref().and_then(|x| x.value),
                    b_value: i.b.as_ref().and_then(|x| x.value),
                    a_verdict: verdict(i.a.as_ref()),
                    b_verdict: verdict(i.b.as_ref()),
                    change: i.change(),
                    reading: i
                        .b
                        .as_ref()
                        .or(i.a.as_ref())
                        .map_or_else(String::new, |x| x.reading.clone()),
                })
                .collect(),
            largest_difference: Differences {
                speed_mm_s: Difference::new(c.speed, m_s_to_mm_s),
                flow_l_min: Difference::new(c.flow, m3_s_to_l_min),
                dp_bar: Difference::new(c.pressure, pa_to_bar),
                leakage_l_min: Difference::new(c.leakage, m3_s_to_l_min),
            },
        }
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a CompareReport always serialises")
    }

    /// The first value that is not finite, if any (an internal error).
    #[must_use]
    pub fn non_finite_key(&self) -> Option<String> {
        let side = |name: &str, s: &SideReport| {
            [
                (
                    "no_load_speed_mm_s.extension",
                    s.no_load_speed_mm_s.extension,
                ),
                (
                    "no_load_speed_mm_s.retraction",
                    s.no_load_speed_mm_s.retraction,
                ),
                ("rest_force_at_null_n", s.rest_force_at_null_n),
                ("max_leakage_l_min", s.max_leakage_l_min),
                ("seized_consumption_l_min", s.seized_consumption_l_min),
            ]
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(k, _)| format!("{name}.{k}"))
        };
        side("a", &self.a)
            .or_else(|| side("b", &self.b))
            .or_else(|| {
                self.sheet
                    .iter()
                    .find(|r| r.change.is_some_and(|v| !v.is_finite()))
                    .map(|r| format!("sheet.{}.change", r.id))
            })
    }

    /// Text for a design review: the figures, the parameters that differ, both sheets.
    #[must_use]
    pub fn to_text(&self) -> String {
        let (a, b) = (&self.a, &self.b);
        let mut s = format!(
            "Comparison: A = {}   B = {}   (one body; changes are B − A)\n\n",
            a.design, b.design
        );
        let _ = writeln!(s, "  {:<44} {:>14} {:>14} {:>12}", "", "A", "B", "B − A");
        self.figure_rows(&mut s);
        let _ = writeln!(
            s,
            "  {:<44} {:>14} {:>14}",
            "sheet: items passing",
            format!("{} of {}", a.sheet_pass, a.sheet_computed),
            format!("{} of {}", b.sheet_pass, b.sheet_computed)
        );
        self.curves_text(&mut s);
        self.parameters_text(&mut s);
        self.sheet_text(&mut s);
        s
    }

    /// The figures' rows, A against B, and the figures whose solve failed.
    fn figure_rows(&self, s: &mut String) {
        let (a, b) = (&self.a, &self.b);
        let mut row = |label: &str, va: f64, vb: f64, digits: usize, unit: &str| {
            figure_row(s, label, va, vb, digits, unit);
        };
        row(
            "no-load speed, extension",
            a.no_load_speed_mm_s.extension,
            b.no_load_speed_mm_s.extension,
            2,
            "mm/s",
        );
        row(
            "no-load speed, retraction",
            a.no_load_speed_mm_s.retraction,
            b.no_load_speed_mm_s.retraction,
            2,
            "mm/s",
        );
        row(
            "|v_ext| − |v_ret| (symmetry)",
            a.speed_symmetry_mm_s,
            b.speed_symmetry_mm_s,
            2,
            "mm/s",
        );
        row(
            "rest force at null (X = 0, ports blocked)",
            a.rest_force_at_null_n,
            b.rest_force_at_null_n,
            1,
            "N",
        );
        row(
            "zero-force opening",
            a.zero_force_opening_um.unwrap_or(f64::NAN),
            b.zero_force_opening_um.unwrap_or(f64::NAN),
            3,
            "µm",
        );
        row(
            "max internal leakage",
            a.max_leakage_l_min,
            b.max_leakage_l_min,
            5,
            "L/min",
        );
        row(
            "seized-spool consumption",
            a.seized_consumption_l_min,
            b.seized_consumption_l_min,
            3,
            "L/min",
        );
        #[allow(clippy::cast_precision_loss)]
        row(
            "slot geometries to make",
            a.slot_geometries as f64,
            b.slot_geometries as f64,
            0,
            "",
        );
        for side in [a, b] {
            if let Some(e) = &side.zero_force_opening_error {
                let _ = writeln!(
                    s,
                    "  zero-force opening of {}: its solve failed: {e}",
                    side.design
                );
            }
        }
    }

    /// The largest differences of the curves, B − A, with where they occur.
    fn curves_text(&self, s: &mut String) {
        let d = &self.largest_difference;
        let _ = writeln!(s, "\n  largest difference of the curves (B − A):");
        for (name, x, unit) in [
            ("speed gain", d.speed_mm_s, "mm/s"),
            ("load flow (ports shorted)", d.flow_l_min, "L/min"),
            ("ΔP (ports blocked)", d.dp_bar, "bar"),
            ("leakage", d.leakage_l_min, "L/min"),
        ] {
            let _ = writeln!(
                s,
                "    {name:<28} {} {unit} at {:.1} %",
                crate::units::format_sig(x.difference, 4),
                x.at_opening_pct
            );
        }
    }

    /// The parameters that differ, A against B.
    fn parameters_text(&self, s: &mut String) {
        let _ = writeln!(s, "\n  parameters that differ ({}):", self.parameters.len());
        let opt =
            |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| crate::units::format_sig(v, 6));
        for p in &self.parameters {
            let _ = writeln!(s, "    {:<40} {:>14} {:>14}", p.key, opt(p.a), opt(p.b));
        }
    }

    /// Both specification sheets side by side, with the readings.
    fn sheet_text(&self, s: &mut String) {
        let _ = writeln!(s, "\n  specification sheet:");
        for r in &self.sheet {
            let value = |v: Option<f64>| {
                v.map_or_else(|| "—".to_string(), |v| crate::units::format_sig(v, 4))
            };
            let mark = if r.a_verdict == r.b_verdict { " " } else { "*" };
            let _ = writeln!(
                s,
                "  {mark} {:<52} {:>5} {:>10} {:>5} {:>10} {:>10} {}",
                r.item,
                r.a_verdict,
                value(r.a_value),
                r.b_verdict,
                value(r.b_value),
                r.change
                    .map_or_else(|| "—".to_string(), |c| format!("{c:+.4}")),
                r.unit
            );
        }
        let _ = writeln!(s, "  (* the verdict changes)");
        let _ = writeln!(s, "  readings (SPEC §18):");
        for r in self.sheet.iter().filter(|r| {
            matches!(
                r.id,
                "dead_stroke" | "reversibility_extension" | "small_amplitude"
            )
        }) {
            let _ = writeln!(s, "    {:<40} {}", r.item, r.reading);
        }
    }
}

/// One figure's row: A, B and B − A with `digits` decimals ("—" for a figure one side
/// does not have).
fn figure_row(s: &mut String, label: &str, va: f64, vb: f64, digits: usize, unit: &str) {
    // A figure one side does not have (a zero-force opening outside the stroke).
    let cell = |v: f64, width: usize, sign: bool| match (v.is_finite(), sign) {
        (false, _) => format!("{:>width$}", "—"),
        (true, false) => format!("{v:>width$.digits$}"),
        (true, true) => format!("{v:>+width$.digits$}"),
    };
    let _ = writeln!(
        s,
        "  {label:<44} {} {} {} {unit}",
        cell(va, 14, false),
        cell(vb, 14, false),
        cell(vb - va, 12, true)
    );
}
