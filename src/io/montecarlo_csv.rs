//! A Monte Carlo sample table (`montecarlo --csv`, a shard of `--sample-range`) read
//! back for `montecarlo --merge`: the rows are the samples exactly as computed (the
//! numbers are written in their shortest exact form, so they read back bit for bit).

use crate::analysis::explore::montecarlo::Sample;
use crate::analysis::spec::Verdict;

/// The samples of one table: the index of its first sample and the samples in order.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleTable {
    /// Index of the first row's sample in the whole run.
    pub first_sample: usize,
    /// The samples.
    pub samples: Vec<Sample>,
}

/// Reads a sample table whose header must be `header` (the table the same run writes),
/// with `tolerances` deviation columns and `items` item columns.
///
/// # Errors
/// A header that is not the run's (another design, tolerance set or sheet), a row that
/// is not contiguous with the one before, or a cell that is not what its column holds,
/// named by line and column.
pub fn read(
    text: &str,
    header: &str,
    tolerances: usize,
    items: usize,
) -> Result<SampleTable, String> {
    let mut lines = text.lines();
    let first = lines
        .next()
        .ok_or("empty file: expected the sample table's header")?;
    if first != header {
        return Err(format!(
            "line 1: the header is not this run's (another design, tolerance set or spec \
             sheet?)\n  found:    {first}\n  expected: {header}"
        ));
    }
    let columns = 1 + tolerances + items + 3;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let mut first_sample = None;
    let mut samples = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| format!("line {line}: {e}"))?;
        if record.len() != columns {
            return Err(format!(
                "line {line}: {} columns, expected {columns}",
                record.len()
            ));
        }
        let index: usize = record[0].parse().map_err(|_| {
            format!(
                "line {line}, column sample: '{}' is not an index",
                &record[0]
            )
        })?;
        let expected = first_sample.map_or(index, |f: usize| f + samples.len());
        if index != expected {
            return Err(format!(
                "line {line}, column sample: {index}, expected {expected} (rows must be \
                 consecutive samples)"
            ));
        }
        first_sample.get_or_insert(index);
        let number = |c: usize| -> Result<f64, String> {
            let cell = &record[c];
            if cell.is_empty() {
                return Ok(f64::NAN);
            }
            cell.parse()
                .map_err(|_| format!("line {line}, column {}: '{cell}' is not a number", c + 1))
        };
        let deviations = (1..=tolerances)
            .map(number)
            .collect::<Result<Vec<_>, _>>()?;
        let values = (1 + tolerances..1 + tolerances + items)
            .map(number)
            .collect::<Result<Vec<_>, _>>()?;
        let v = 1 + tolerances + items + 1;
        let letters = &record[v];
        if letters.chars().count() != items {
            return Err(format!(
                "line {line}, column verdicts: '{letters}' has {} letters, expected {items}",
                letters.chars().count()
            ));
        }
        let verdicts = letters
            .chars()
            .map(|c| match c {
                'P' => Ok(Verdict::Pass),
                'F' => Ok(Verdict::Fail),
                '-' => Ok(Verdict::NotComputed),
                other => Err(format!(
                    "line {line}, column verdicts: '{other}' is not P, F or -"
                )),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let invalid = (!record[v + 1].is_empty()).then(|| record[v + 1].to_string());
        let sample = Sample {
            deviations,
            values,
            verdicts,
            invalid,
        };
        let pass = &record[v - 1];
        if pass != sample.passes().to_string() {
            return Err(format!(
                "line {line}, column pass: '{pass}' disagrees with the verdicts '{letters}'"
            ));
        }
        samples.push(sample);
    }
    Ok(SampleTable {
        first_sample: first_sample.unwrap_or(0),
        samples,
    })
}
