//! Results of real tests for a design of experiments (CSV): the factor columns are design
//! keys, the other columns responses.

use super::table::{CsvError, read_table};
use crate::design::Param;

/// Results of real tests for a design of experiments: factor columns (design keys) and
/// response columns (any other names), one row per test.
#[derive(Clone, Debug, PartialEq)]
pub struct DoeResults {
    /// Factors (design parameters), in column order.
    pub factor_keys: Vec<Param>,
    /// Response names, in column order.
    pub response_keys: Vec<String>,
    /// Factor values per test.
    pub runs: Vec<Vec<f64>>,
    /// Responses per test.
    pub y: Vec<Vec<f64>>,
}

/// Reads typed or imported test results for the DOE: columns named by a design
/// parameter's key for which `is_factor` holds are factors, the others responses (a `run`
/// column is ignored). The tool's own DOE export reads back.
///
/// # Errors
/// [`CsvError`] with the line; no factor or no response column is a missing column.
pub fn read_doe_results(
    text: &str,
    is_factor: impl Fn(Param) -> bool,
) -> Result<DoeResults, CsvError> {
    let factor_of = |h: &str| Param::from_key(h).filter(|&p| is_factor(p));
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
        .filter(|&i| factor_of(&table.header[i]).is_some())
        .collect();
    let responses: Vec<usize> = (0..table.header.len())
        .filter(|&i| factor_of(&table.header[i]).is_none() && table.header[i] != "run")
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
        factor_keys: factors
            .iter()
            .filter_map(|&i| factor_of(&table.header[i]))
            .collect(),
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
