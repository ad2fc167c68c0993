//! Measured test-bench curves (flow gain, pressure gain, leakage, speed gain) from CSV.

use super::table::{CsvError, read_table};
use crate::io::reference::CURVE_COLUMNS;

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
    use crate::analysis::bench::measured::MeasuredData;
    let table = read_table(text, &MEASURED_COLUMNS)?;
    let has = |c: &str| table.header.iter().any(|h| h == c);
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
    let (opening, unit) = openings(&table)?;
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

/// The opening column of a bench table (`opening_mm` wins over `opening_pct`), strictly
/// increasing, at least two rows.
///
/// # Errors
/// [`CsvError`] naming the line: no opening column, openings that do not increase, fewer
/// than two rows.
pub(crate) fn openings(
    table: &super::table::Table,
) -> Result<(Vec<f64>, crate::analysis::bench::measured::OpeningUnit), CsvError> {
    use crate::analysis::bench::measured::OpeningUnit;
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
    let io = table.column(opening_col)?;
    let mut opening: Vec<f64> = Vec::with_capacity(table.rows.len());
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
    Ok((opening, unit))
}
