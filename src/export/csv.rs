//! CSV at the edge: the curves table written by `valve-designer curves` and the window's
//! export, and the reference speed-gain curve read from a measured CSV (SPEC §8).
//!
//! Reading accepts spreadsheet habits: `,` or `;` separators, and a decimal comma when
//! the separator is `;`. Columns are chosen by their header names, which carry units.

use crate::analysis::{CurveSet, ReferenceKind, SpeedReference};
use crate::units::{m_s_to_mm_s, m_to_mm, m3_s_to_l_min, mm_s_to_m_s, pa_to_bar};

/// Columns of the curves table, in order (units in the names).
pub const CURVE_COLUMNS: [&str; 8] = [
    "opening_pct",
    "opening_mm",
    "flow_l_min",
    "p1_bar",
    "p2_bar",
    "dp_bar",
    "leakage_l_min",
    "speed_mm_s",
];

/// Errors of reading a CSV file; each names the line (1-based, header = line 1).
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// The file has no header row.
    #[error("empty file: expected a header row with opening_pct and speed_mm_s")]
    Empty,
    /// A required column is missing.
    #[error("line {line}: missing column '{column}' (header has: {header})")]
    MissingColumn {
        /// Line of the header row.
        line: usize,
        /// Column name.
        column: String,
        /// The header as read.
        header: String,
    },
    /// A column that this reader does not know.
    #[error("line {line}: unknown column '{column}': allowed columns are {allowed}")]
    UnknownColumn {
        /// Line of the header row.
        line: usize,
        /// Column name.
        column: String,
        /// Allowed names.
        allowed: String,
    },
    /// A cell that is not a finite number.
    #[error("line {line}, column '{column}': '{text}' is not a finite number")]
    NotANumber {
        /// Line number.
        line: usize,
        /// Column name.
        column: String,
        /// Cell text.
        text: String,
    },
    /// A row with the wrong number of cells.
    #[error("line {line}: {found} cells, the header has {expected}")]
    RowLength {
        /// Line number.
        line: usize,
        /// Cells found.
        found: usize,
        /// Cells expected.
        expected: usize,
    },
    /// Openings not strictly increasing.
    #[error("line {line}: opening_pct = {value} does not increase (previous {previous})")]
    NotIncreasing {
        /// Line number.
        line: usize,
        /// The value.
        value: f64,
        /// The previous value.
        previous: f64,
    },
    /// Too few rows.
    #[error("{rows} data rows: at least 2 are needed")]
    TooFewRows {
        /// Rows found.
        rows: usize,
    },
    /// Malformed CSV (quotes, encoding).
    #[error("line {line}: {message}")]
    Malformed {
        /// Line number.
        line: usize,
        /// Parser message.
        message: String,
    },
}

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
    let mut out = CURVE_COLUMNS.join(",");
    out.push('\n');
    for (row, values) in curve_rows(curves).iter().enumerate() {
        for (i, v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(NonFiniteError {
                    column: CURVE_COLUMNS[i],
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

/// A number with 10 significant digits (plain notation for everyday magnitudes), enough
/// to read the model's precision back.
fn format_number(v: f64) -> String {
    crate::units::format_sig(v, 10)
}

/// A table read from CSV: column names and numeric rows with their line numbers.
struct Table {
    header: Vec<String>,
    header_line: usize,
    rows: Vec<(usize, Vec<f64>)>,
}

fn read_table(text: &str, allowed: &[&str]) -> Result<Table, CsvError> {
    let first_line = text
        .lines()
        .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .ok_or(CsvError::Empty)?;
    let semicolon = first_line.contains(';');
    let mut reader = ::csv::ReaderBuilder::new()
        .delimiter(if semicolon { b';' } else { b',' })
        .has_headers(false)
        .flexible(true)
        .trim(::csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    // Physical line numbers of the lines that hold records (not blank, not comments);
    // the k-th record read is on data_lines[k].
    let data_lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(i, _)| i + 1)
        .collect();
    let line_of = |k: usize| data_lines.get(k).copied().unwrap_or(0);
    let header_line = line_of(0);
    let mut records = reader.records();
    let header_rec = records
        .next()
        .ok_or(CsvError::Empty)?
        .map_err(|e| malformed(&e, header_line))?;
    let header: Vec<String> = header_rec
        .iter()
        .map(|h| h.trim_start_matches('\u{feff}').to_string())
        .collect();
    for h in &header {
        if !allowed.contains(&h.as_str()) {
            return Err(CsvError::UnknownColumn {
                line: header_line,
                column: h.clone(),
                allowed: allowed.join(", "),
            });
        }
    }
    let mut rows = Vec::new();
    let mut k = 0;
    for rec in records {
        let rec = rec.map_err(|e| malformed(&e, line_of(k + 1)))?;
        if rec.iter().all(str::is_empty) {
            continue;
        }
        k += 1;
        let line = line_of(k);
        if rec.len() != header.len() {
            return Err(CsvError::RowLength {
                line,
                found: rec.len(),
                expected: header.len(),
            });
        }
        let mut values = Vec::with_capacity(rec.len());
        for (cell, column) in rec.iter().zip(&header) {
            let normalised = if semicolon {
                cell.replace(',', ".")
            } else {
                cell.to_string()
            };
            let v: f64 = normalised.parse().map_err(|_| CsvError::NotANumber {
                line,
                column: column.clone(),
                text: cell.to_string(),
            })?;
            if !v.is_finite() {
                return Err(CsvError::NotANumber {
                    line,
                    column: column.clone(),
                    text: cell.to_string(),
                });
            }
            values.push(v);
        }
        rows.push((line, values));
    }
    Ok(Table {
        header,
        header_line,
        rows,
    })
}

fn malformed(e: &::csv::Error, line: usize) -> CsvError {
    CsvError::Malformed {
        line,
        message: e.to_string(),
    }
}

impl Table {
    fn column(&self, name: &str) -> Result<usize, CsvError> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| CsvError::MissingColumn {
                line: self.header_line,
                column: name.to_string(),
                header: self.header.join(", "),
            })
    }
}

/// Comment line that marks a reference file as a model stand-in (SPEC §8): whatever the
/// caller asks, such a file is never labelled as measured.
pub const STAND_IN_MARKER: &str = "# reference-kind: model stand-in";

/// Reads a table whose header must hold exactly the `columns` (any order); returns the
/// rows in the order of `columns`.
///
/// # Errors
/// [`CsvError`] naming the line for a missing or unknown column, a cell that is not a
/// number or a short row; [`CsvError::TooFewRows`] below two rows.
pub fn read_columns(text: &str, columns: &[&str]) -> Result<Vec<Vec<f64>>, CsvError> {
    let table = read_table(text, columns)?;
    let index: Vec<usize> = columns
        .iter()
        .map(|c| table.column(c))
        .collect::<Result<_, _>>()?;
    let rows: Vec<Vec<f64>> = table
        .rows
        .iter()
        .map(|(_, values)| index.iter().map(|&i| values[i]).collect())
        .collect();
    if rows.len() < 2 {
        return Err(CsvError::TooFewRows { rows: rows.len() });
    }
    Ok(rows)
}

/// Columns a measured-data CSV may have: one opening column (`opening_mm` or
/// `opening_pct`; the tool's own export has both and `opening_mm` wins) and any of the
/// measured quantities (`dp_bar` is accepted and ignored: it is P1 − P2).
pub const MEASURED_COLUMNS: [&str; 8] = CURVE_COLUMNS;

/// Reads measured test-bench curves: flow gain (`flow_l_min`), pressure gain (`p1_bar`
/// with `p2_bar`), leakage (`leakage_l_min`), speed gain (`speed_mm_s`), against
/// `opening_mm` or `opening_pct`. Spreadsheet habits accepted (`;`, decimal comma).
///
/// # Errors
/// [`CsvError`] with the line: missing opening column, no measured column, p1 without
/// p2, unknown column, text in a number cell, a short row, openings that do not increase.
pub fn read_measured(
    text: &str,
    name: &str,
) -> Result<crate::analysis::bench::measured::MeasuredData, CsvError> {
    use crate::analysis::bench::measured::{MeasuredData, OpeningUnit};
    let table = read_table(text, &MEASURED_COLUMNS)?;
    let has = |c: &str| table.header.iter().any(|h| h == c);
    let (opening_col, unit) = if has("opening_mm") {
        ("opening_mm", OpeningUnit::Mm)
    } else if has("opening_pct") {
        ("opening_pct", OpeningUnit::Pct)
    } else {
        return Err(CsvError::MissingColumn {
            line: table.header_line,
            column: "opening_mm or opening_pct".to_string(),
            header: table.header.join(", "),
        });
    };
    let data_columns = [
        "flow_l_min",
        "p1_bar",
        "p2_bar",
        "leakage_l_min",
        "speed_mm_s",
    ];
    if !data_columns.iter().any(|c| has(c)) {
        return Err(CsvError::MissingColumn {
            line: table.header_line,
            column: data_columns.join(" or "),
            header: table.header.join(", "),
        });
    }
    if has("p1_bar") != has("p2_bar") {
        let missing = if has("p1_bar") { "p2_bar" } else { "p1_bar" };
        return Err(CsvError::MissingColumn {
            line: table.header_line,
            column: format!("{missing} (pressure gain needs p1_bar and p2_bar)"),
            header: table.header.join(", "),
        });
    }
    let io = table.column(opening_col)?;
    let mut opening = Vec::with_capacity(table.rows.len());
    for (line, values) in &table.rows {
        let x = values[io];
        if let Some(&previous) = opening.last()
            && x <= previous
        {
            return Err(CsvError::NotIncreasing {
                line: *line,
                value: x,
                previous,
            });
        }
        opening.push(x);
    }
    if opening.len() < 2 {
        return Err(CsvError::TooFewRows {
            rows: opening.len(),
        });
    }
    let column = |c: &str, scale: f64| -> Option<Vec<f64>> {
        let i = table.header.iter().position(|h| h == c)?;
        Some(table.rows.iter().map(|(_, v)| v[i] * scale).collect())
    };
    Ok(MeasuredData {
        name: name.to_string(),
        opening,
        opening_unit: Some(unit),
        flow_m3_s: column("flow_l_min", crate::units::M3_S_PER_L_MIN),
        p1_pa: column("p1_bar", crate::units::PA_PER_BAR),
        p2_pa: column("p2_bar", crate::units::PA_PER_BAR),
        leakage_m3_s: column("leakage_l_min", crate::units::M3_S_PER_L_MIN),
        speed_m_s: column("speed_mm_s", 1e-3),
    })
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
        let _ = write!(s, ",{}", f.key);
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

/// Results of real tests for a design of experiments: factor columns (design keys) and
/// response columns (any other names), one row per test.
#[derive(Clone, Debug, PartialEq)]
pub struct DoeResults {
    /// Factor keys (design parameters), in column order.
    pub factor_keys: Vec<String>,
    /// Response names, in column order.
    pub response_keys: Vec<String>,
    /// Factor values per test.
    pub runs: Vec<Vec<f64>>,
    /// Responses per test.
    pub y: Vec<Vec<f64>>,
}

/// Reads typed or imported test results for the DOE: columns for which `is_factor` holds
/// are factors, the others responses (a `run` column is ignored). The tool's own DOE
/// export reads back.
///
/// # Errors
/// [`CsvError`] with the line; no factor or no response column is a missing column.
pub fn read_doe_results(
    text: &str,
    is_factor: impl Fn(&str) -> bool,
) -> Result<DoeResults, CsvError> {
    let first = text
        .lines()
        .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .ok_or(CsvError::Empty)?;
    let sep = if first.contains(';') { ';' } else { ',' };
    let header: Vec<String> = first
        .split(sep)
        .map(|h| h.trim().trim_start_matches('\u{feff}').to_string())
        .collect();
    let allowed: Vec<&str> = header.iter().map(String::as_str).collect();
    let table = read_table(text, &allowed)?;
    let factors: Vec<usize> = (0..table.header.len())
        .filter(|&i| is_factor(&table.header[i]))
        .collect();
    let responses: Vec<usize> = (0..table.header.len())
        .filter(|&i| !is_factor(&table.header[i]) && table.header[i] != "run")
        .collect();
    if factors.is_empty() {
        return Err(CsvError::MissingColumn {
            line: table.header_line,
            column: "a factor (a design key such as slot.small_base_mm)".into(),
            header: table.header.join(", "),
        });
    }
    if responses.is_empty() {
        return Err(CsvError::MissingColumn {
            line: table.header_line,
            column: "a response".into(),
            header: table.header.join(", "),
        });
    }
    if table.rows.len() < 2 {
        return Err(CsvError::TooFewRows {
            rows: table.rows.len(),
        });
    }
    Ok(DoeResults {
        factor_keys: factors.iter().map(|&i| table.header[i].clone()).collect(),
        response_keys: responses.iter().map(|&i| table.header[i].clone()).collect(),
        runs: table
            .rows
            .iter()
            .map(|(_, v)| factors.iter().map(|&i| v[i]).collect())
            .collect(),
        y: table
            .rows
            .iter()
            .map(|(_, v)| responses.iter().map(|&i| v[i]).collect())
            .collect(),
    })
}

/// Every Monte Carlo sample: the deviations drawn, the outputs and pass/fail.
#[must_use]
pub fn montecarlo_to_csv(r: &crate::analysis::explore::montecarlo::McResult) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("sample");
    for t in &r.tolerances {
        let _ = write!(s, ",d_{}", t.key);
    }
    s.push_str(
        ",speed_ext_mm_s,speed_ret_mm_s,worst_dv_mm_s,dead_stroke_mm,max_leakage_l_min,pass\n",
    );
    for (k, smp) in r.samples.iter().enumerate() {
        let _ = write!(s, "{k}");
        for v in smp.deviations.iter().chain(smp.outputs.iter()) {
            let _ = write!(s, ",{}", format_number(*v));
        }
        let _ = writeln!(s, ",{}", smp.passes());
    }
    s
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
            format_number(r.speed_extension_m_s * 1e3),
            format_number(r.speed_retraction_m_s * 1e3),
            r.in_band
        );
    }
    s
}

/// The shipped reference of the existing servo (a model stand-in, SPEC §8).
///
/// # Panics
/// Never in a tested build: the shipped file is checked by the test suite.
#[must_use]
pub fn default_reference() -> SpeedReference {
    #[allow(clippy::expect_used)]
    read_speed_reference(
        crate::design::presets::REFERENCE_STAND_IN_CSV,
        crate::design::presets::REFERENCE_STAND_IN_NAME,
        ReferenceKind::ModelStandIn,
    )
    .expect("the shipped reference CSV reads (tested)")
}

/// Reads a measured speed-gain curve (columns `opening_pct`, `speed_mm_s`; the other
/// columns of the tool's own curves export are accepted and ignored) as a reference.
/// Lines starting with `#` are comments; a file carrying [`STAND_IN_MARKER`] is labelled
/// [`ReferenceKind::ModelStandIn`].
///
/// # Errors
/// [`CsvError`] naming the line for a missing or unknown column, a cell that is not a
/// number, a short row, or openings that do not increase.
pub fn read_speed_reference(
    text: &str,
    name: &str,
    kind: ReferenceKind,
) -> Result<SpeedReference, CsvError> {
    let table = read_table(text, &CURVE_COLUMNS)?;
    let io = table.column("opening_pct")?;
    let iv = table.column("speed_mm_s")?;
    let mut opening_pct = Vec::with_capacity(table.rows.len());
    let mut speed_m_s = Vec::with_capacity(table.rows.len());
    for (line, values) in &table.rows {
        let x = values[io];
        if let Some(&previous) = opening_pct.last()
            && x <= previous
        {
            return Err(CsvError::NotIncreasing {
                line: *line,
                value: x,
                previous,
            });
        }
        opening_pct.push(x);
        speed_m_s.push(mm_s_to_m_s(values[iv]));
    }
    if opening_pct.len() < 2 {
        return Err(CsvError::TooFewRows {
            rows: opening_pct.len(),
        });
    }
    let stand_in = text.lines().any(|l| l.trim() == STAND_IN_MARKER);
    Ok(SpeedReference {
        name: name.to_string(),
        kind: if stand_in {
            ReferenceKind::ModelStandIn
        } else {
            kind
        },
        opening_pct,
        speed_m_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::statics::curves::static_curves;
    use crate::design::presets;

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
