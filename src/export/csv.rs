//! CSV writers: the curves table written by `valve-designer curves` and the window's
//! export, the DOE runs, the Monte Carlo samples and the pre-design table. (The readers
//! are in `io/`.)

use crate::analysis::CurveSet;
use crate::units::{m_s_to_mm_s, m_to_mm, m3_s_to_l_min, pa_to_bar};

pub use crate::io::reference::CURVE_COLUMNS;

/// Errors of writing the curves table.
#[derive(Debug, PartialEq, Eq, thiserror::Error)]
#[error("non-finite value in column {column} at row {row}: refusing to write it")]
pub struct NonFiniteError {
    /// Column name.
    pub column: &'static str,
    /// Row index (0-based, data rows).
    pub row: usize,
}

/// Rows of the curves table in engineering units, columns [`CURVE_COLUMNS`].
#[must_use]
pub fn curve_rows(curves: &CurveSet) -> Vec<[f64; 8]> {
    (0..curves.len())
        .map(|k| {
            [
                curves.opening_pct[k],
                m_to_mm(curves.opening_m[k]),
                m3_s_to_l_min(curves.load_flow_m3_s[k]),
                pa_to_bar(curves.p1_pa[k]),
                pa_to_bar(curves.p2_pa[k]),
                pa_to_bar(curves.p1_pa[k] - curves.p2_pa[k]),
                m3_s_to_l_min(curves.leakage_m3_s[k]),
                m_s_to_mm_s(curves.speed_m_s[k]),
            ]
        })
        .collect()
}

/// The curves table as CSV text with a header row.
///
/// # Errors
/// [`NonFiniteError`] if any value is NaN or infinite (never on a converged analysis).
pub fn curves_to_csv(curves: &CurveSet) -> Result<String, NonFiniteError> {
    let rows: Vec<Vec<f64>> = curve_rows(curves).iter().map(|r| r.to_vec()).collect();
    table_to_csv(&CURVE_COLUMNS, &rows)
}

/// Any table of numbers as CSV text with a header row, 10 significant digits.
///
/// # Errors
/// [`NonFiniteError`] if any value is NaN or infinite.
pub fn table_to_csv(columns: &[&'static str], rows: &[Vec<f64>]) -> Result<String, NonFiniteError> {
    let mut out = columns.join(",");
    out.push('\n');
    for (row, values) in rows.iter().enumerate() {
        for (i, v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(NonFiniteError {
                    column: columns[i],
                    row,
                });
            }
            if i > 0 {
                out.push(',');
            }
            out.push_str(&format_number(*v));
        }
        out.push('\n');
    }
    Ok(out)
}

/// Columns of the tandem table (`curves --mode tandem`).
pub const TANDEM_COLUMNS: [&str; 11] = [
    "opening_pct",
    "opening_mm",
    "body2_opening_mm",
    "speed_mm_s",
    "single_body_speed_mm_s",
    "p1_body1_bar",
    "p2_body1_bar",
    "p1_body2_bar",
    "p2_body2_bar",
    "force_body1_n",
    "force_body2_n",
];

/// Rows of the tandem table in engineering units, columns [`TANDEM_COLUMNS`].
#[must_use]
pub fn tandem_rows(
    r: &crate::analysis::redundancy::Redundancy,
    desync_m: f64,
    x_max_m: f64,
) -> Vec<Vec<f64>> {
    (0..r.opening_m.len())
        .map(|k| {
            let m = &r.tandem_motion[k];
            vec![
                r.opening_pct[k],
                m_to_mm(r.opening_m[k]),
                m_to_mm((r.opening_m[k] + desync_m).clamp(-x_max_m, x_max_m)),
                m_s_to_mm_s(m.speed_m_s),
                m_s_to_mm_s(r.single_speed_m_s[k]),
                pa_to_bar(m.pressures_pa[0][0]),
                pa_to_bar(m.pressures_pa[0][1]),
                pa_to_bar(m.pressures_pa[1][0]),
                pa_to_bar(m.pressures_pa[1][1]),
                m.forces_n[0],
                m.forces_n[1],
            ]
        })
        .collect()
}

/// Columns of the seized-spool table (`curves --mode seized`): the curves' columns
/// against the main-spool position, and the back-up spool's displacement.
pub const SEIZED_COLUMNS: [&str; 9] = [
    "opening_pct",
    "opening_mm",
    "flow_l_min",
    "p1_bar",
    "p2_bar",
    "dp_bar",
    "leakage_l_min",
    "speed_mm_s",
    "backup_mm",
];

/// Rows of the seized-spool table, columns [`SEIZED_COLUMNS`].
#[must_use]
pub fn seized_rows(s: &crate::analysis::redundancy::SeizedSpool) -> Vec<Vec<f64>> {
    curve_rows(&s.curves)
        .iter()
        .zip(&s.backup_m)
        .map(|(r, &y)| {
            let mut row = r.to_vec();
            row.push(m_to_mm(y));
            row
        })
        .collect()
}

/// A number with 10 significant digits (plain notation for everyday magnitudes), enough
/// to read the model's precision back.
fn format_number(v: f64) -> String {
    crate::units::format_sig(v, 10)
}

/// The DOE table: one row per run with the factor values and the responses.
#[must_use]
pub fn doe_to_csv(
    factors: &[crate::analysis::explore::doe::Factor],
    response_keys: &[String],
    runs: &[Vec<f64>],
    y: &[Vec<f64>],
) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("run");
    for f in factors {
        let _ = write!(s, ",{}", f.param);
    }
    for r in response_keys {
        let _ = write!(s, ",{r}");
    }
    s.push('\n');
    for (k, (run, row)) in runs.iter().zip(y).enumerate() {
        let _ = write!(s, "{}", k + 1);
        for v in run.iter().chain(row) {
            let _ = write!(s, ",{}", format_number(*v));
        }
        s.push('\n');
    }
    s
}

/// The Monte Carlo's sample table: `sample`, `d_<key>` per tolerance, `<item>_<unit>`
/// per spec item, `pass`, `verdicts` (one letter per item in sheet order: `P` pass, `F`
/// fail, `-` not computed) and `invalid` (why a sample made no valve), one row per
/// sample ([`montecarlo_row`]). Numbers are in their shortest exact form, so a table
/// reads back bit for bit (`montecarlo --merge`).
#[must_use]
pub fn montecarlo_to_csv(r: &crate::analysis::explore::montecarlo::McResult) -> String {
    let mut s = montecarlo_header(&r.tolerances, &r.items);
    s.push('\n');
    for (k, smp) in r.samples.iter().enumerate() {
        montecarlo_row(&mut s, r.first_sample + k, smp);
    }
    s
}

/// One row of the sample table (with its newline): the sample's index in the whole run,
/// its deviations and values, pass, the verdicts (P, F, -) and why it made no valve. The
/// command line writes the rows as the run's stream gives them.
pub fn montecarlo_row(
    s: &mut String,
    index: usize,
    smp: &crate::analysis::explore::montecarlo::Sample,
) {
    use std::fmt::Write as _;
    let _ = write!(s, "{index}");
    for v in smp.deviations.iter().chain(smp.values.iter()) {
        // Empty where an item was not computed (or the sample made no geometry).
        if v.is_finite() {
            let _ = write!(s, ",{v}");
        } else {
            s.push(',');
        }
    }
    let verdicts: String = smp
        .verdicts
        .iter()
        .map(|v| match v {
            crate::analysis::spec::Verdict::Pass => 'P',
            crate::analysis::spec::Verdict::Fail => 'F',
            crate::analysis::spec::Verdict::NotComputed
            | crate::analysis::spec::Verdict::Info
            | crate::analysis::spec::Verdict::Declared
            | crate::analysis::spec::Verdict::Stated => '-',
        })
        .collect();
    let invalid = smp.invalid.as_deref().map_or(String::new(), |why| {
        format!(
            "\"{}\"",
            why.replace('"', "\"\"").replace(['\n', '\r'], " ")
        )
    });
    let _ = writeln!(s, ",{},{verdicts},{invalid}", smp.passes());
}

/// The sample table's header line (without the newline).
#[must_use]
pub fn montecarlo_header(
    tolerances: &[crate::analysis::explore::montecarlo::Tolerance],
    items: &[crate::analysis::explore::montecarlo::McItem],
) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("sample");
    for t in tolerances {
        let _ = write!(s, ",d_{}", t.param);
    }
    for item in items {
        let _ = write!(s, ",{}_{}", item.id, unit_suffix(&item.unit));
    }
    s.push_str(",pass,verdicts,invalid");
    s
}

/// A unit as a column-name suffix: `mm/s` → `mm_s`, `L/min` → `l_min`, `µm` → `um`,
/// `°C` → `c`, `%` → `pct`, `dB` → `db`.
fn unit_suffix(unit: &str) -> String {
    unit.replace('µ', "u")
        .replace('°', "")
        .replace('%', "pct")
        .replace('/', "_")
        .to_lowercase()
}

/// The pre-design iteration table.
#[must_use]
pub fn predesign_to_csv(p: &crate::analysis::explore::predesign::PreDesign) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "width_mm,full_open_area_mm2,sigma_mm,seized_l_min,speed_ext_mm_s,speed_ret_mm_s,in_band\n",
    );
    for r in &p.rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            format_number(r.width_mm),
            format_number(r.full_open_area_mm2),
            r.sigma_mm.map_or(String::new(), format_number),
            format_number(r.seized_m3_s / crate::units::M3_S_PER_L_MIN),
            format_number(crate::units::m_s_to_mm_s(r.speed_extension_m_s)),
            format_number(crate::units::m_s_to_mm_s(r.speed_retraction_m_s)),
            r.in_band
        );
    }
    s
}

/// The readers of `io/` against these writers: round trips and their errors.
#[cfg(test)]
mod tests {
    use super::curves_to_csv;
    use crate::analysis::statics::curves::static_curves;
    use crate::analysis::{ReferenceKind, SpeedReference};
    use crate::design::presets;
    use crate::io::measured::read_measured;
    use crate::io::reference::{STAND_IN_MARKER, default_reference, read_speed_reference};
    use crate::io::table::CsvError;

    fn read(text: &str) -> Result<SpeedReference, CsvError> {
        read_speed_reference(text, "t", ReferenceKind::Measured)
    }

    #[test]
    fn reads_comma_and_semicolon_with_decimal_comma() {
        let a = read("opening_pct,speed_mm_s\n-100,-98.5\n100,101.25\n").unwrap();
        let b = read("opening_pct;speed_mm_s\n-100;-98,5\n100;101,25\n").unwrap();
        assert_eq!(a.opening_pct, b.opening_pct);
        assert_eq!(a.speed_m_s, b.speed_m_s);
        assert!((a.speed_m_s[1] - 0.10125).abs() < 1e-15);
    }

    #[test]
    fn every_error_names_its_line() {
        assert_eq!(read(""), Err(CsvError::Empty));
        assert!(
            matches!(read("opening_pct\n1\n2\n"), Err(CsvError::MissingColumn { column, .. }) if column == "speed_mm_s")
        );
        assert!(
            matches!(read("opening_pct,speed,speed_mm_s\n"), Err(CsvError::UnknownColumn { column, .. }) if column == "speed")
        );
        assert_eq!(
            read("opening_pct,speed_mm_s\n0,1\n1,x\n")
                .unwrap_err()
                .to_string(),
            "line 3, column 'speed_mm_s': 'x' is not a finite number"
        );
        assert_eq!(
            read("opening_pct,speed_mm_s\n0,1\n1,NaN\n")
                .unwrap_err()
                .to_string(),
            "line 3, column 'speed_mm_s': 'NaN' is not a finite number"
        );
        assert_eq!(
            read("opening_pct,speed_mm_s\n0,1\n1\n")
                .unwrap_err()
                .to_string(),
            "line 3: 1 cells, the header has 2"
        );
        assert_eq!(
            read("opening_pct,speed_mm_s\n0,1\n0,2\n")
                .unwrap_err()
                .to_string(),
            "line 3: opening_pct = 0 does not increase (previous 0)"
        );
        assert_eq!(
            read("opening_pct,speed_mm_s\n0,1\n"),
            Err(CsvError::TooFewRows { rows: 1 })
        );
    }

    #[test]
    fn curves_export_round_trips_as_a_reference() {
        let servo = presets::default_design().to_servo().unwrap();
        let curves = static_curves(&servo, 41).unwrap();
        let text = curves_to_csv(&curves).unwrap();
        let r = read(&text).unwrap();
        assert_eq!(r.opening_pct.len(), 41);
        for (a, b) in r.speed_m_s.iter().zip(&curves.speed_m_s) {
            assert!((a - b).abs() <= 1e-12 + 1e-9 * b.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn comments_are_skipped_and_the_stand_in_marker_wins() {
        let text =
            format!("{STAND_IN_MARKER}\n# computed\nopening_pct,speed_mm_s\n0,0\n# mid\n10,x\n");
        assert_eq!(
            read(&text).unwrap_err().to_string(),
            "line 6, column 'speed_mm_s': 'x' is not a finite number"
        );
        let text = format!("{STAND_IN_MARKER}\nopening_pct,speed_mm_s\n0,0\n10,1\n");
        assert_eq!(read(&text).unwrap().kind, ReferenceKind::ModelStandIn);
    }

    #[test]
    fn shipped_reference_is_the_stand_in_model_and_says_so() {
        let r = default_reference();
        assert_eq!(r.kind, ReferenceKind::ModelStandIn);
        let design = presets::load(presets::REFERENCE_STAND_IN_PRESET).unwrap();
        let curves = static_curves(&design.to_servo().unwrap(), 401).unwrap();
        assert_eq!(r.opening_pct.len(), 401);
        for (a, b) in r.speed_m_s.iter().zip(&curves.speed_m_s) {
            // Regenerate assets/reference/ (see its header) if the model changed.
            assert!((a - b).abs() < 1e-5, "{a} vs {b} m/s");
        }
    }

    #[test]
    fn measured_data_reads_and_refuses_with_the_line() {
        let m = read_measured("opening_mm;flow_l_min\n-0,5;-1,5\n0;0\n0,5;1,5\n", "m").unwrap();
        assert_eq!(m.opening, vec![-0.5, 0.0, 0.5]);
        assert!((m.flow_m3_s.as_ref().unwrap()[2] - 2.5e-5).abs() < 1e-15);
        assert!(m.p1_pa.is_none());
        let e = |t: &str| read_measured(t, "m").unwrap_err().to_string();
        assert_eq!(
            e("flow_l_min\n1\n2\n"),
            "line 1: missing column 'opening_mm or opening_pct' (header has: flow_l_min)"
        );
        assert!(e("opening_pct\n1\n2\n").contains("missing column 'flow_l_min or p1_bar"));
        assert!(e("opening_pct,p1_bar\n1,2\n2,3\n").contains("missing column 'p2_bar"));
        assert!(e("opening_pct,torque_nm\n1,2\n").contains("unknown column 'torque_nm'"));
        assert_eq!(
            e("# bench 3\nopening_pct,flow_l_min\n1,2\n2,two\n"),
            "line 4, column 'flow_l_min': 'two' is not a finite number"
        );
        assert_eq!(
            e("opening_pct,flow_l_min\n1,2\n1,3\n"),
            "line 3: opening_pct = 1 does not increase (previous 1)"
        );
        assert_eq!(
            e("opening_pct,flow_l_min\n1,2\n2\n"),
            "line 3: 1 cells, the header has 2"
        );
        assert_eq!(e(""), CsvError::Empty.to_string());
    }

    #[test]
    fn measured_import_round_trips_the_curves_export() {
        let servo = presets::default_design().to_servo().unwrap();
        let curves = static_curves(&servo, 41).unwrap();
        let m = read_measured(&curves_to_csv(&curves).unwrap(), "own").unwrap();
        assert_eq!(
            m.opening_unit,
            Some(crate::analysis::bench::measured::OpeningUnit::Mm)
        );
        assert_eq!(m.quantities().len(), 5);
        let model = crate::analysis::bench::measured::model_at_measured(&servo, &m).unwrap();
        for err in crate::analysis::bench::measured::model_errors(&m, &model) {
            assert!(err.max_pct_fs < 1e-5, "{err:?}");
        }
    }

    #[test]
    fn interpolation_and_coverage() {
        let r = read("opening_pct,speed_mm_s\n-50,-50\n50,50\n").unwrap();
        assert_eq!(r.speed_at(0.0), Some(0.0));
        assert!((r.speed_at(25.0).unwrap() - 0.025).abs() < 1e-15);
        assert_eq!(r.speed_at(60.0), None);
    }
}
