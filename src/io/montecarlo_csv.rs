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

/// Why a sample table does not read: each names its line (and column).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SampleTableError {
    /// No header line.
    #[error("empty file: expected the sample table's header")]
    Empty,
    /// A header that is not the run's.
    #[error(
        "line 1: the header is not this run's (another design, tolerance set or spec sheet?)\n  found:    {found}\n  expected: {expected}"
    )]
    Header {
        /// The file's header.
        found: String,
        /// The run's.
        expected: String,
    },
    /// The CSV itself (quoting, encoding).
    #[error("line {line}: {message}")]
    Csv {
        /// The line.
        line: usize,
        /// The CSV reader's message.
        message: String,
    },
    /// A row of the wrong width.
    #[error("line {line}: {found} columns, expected {expected}")]
    Columns {
        /// The line.
        line: usize,
        /// Its columns.
        found: usize,
        /// The table's.
        expected: usize,
    },
    /// A sample index that does not read.
    #[error("line {line}, column sample: '{cell}' is not an index")]
    Index {
        /// The line.
        line: usize,
        /// The cell.
        cell: String,
    },
    /// A row that does not follow the one before.
    #[error(
        "line {line}, column sample: {index}, expected {expected} (rows must be consecutive samples)"
    )]
    NotConsecutive {
        /// The line.
        line: usize,
        /// Its index.
        index: usize,
        /// The index that follows the row before.
        expected: usize,
    },
    /// A cell that is not a finite number (a value not computed is written empty; a
    /// deviation never is).
    #[error("line {line}, column {column}: '{cell}' is not a finite number")]
    Number {
        /// The line.
        line: usize,
        /// The column (1-based).
        column: usize,
        /// The cell.
        cell: String,
    },
    /// A verdicts cell of the wrong length.
    #[error("line {line}, column verdicts: '{letters}' has {found} letters, expected {expected}")]
    VerdictCount {
        /// The line.
        line: usize,
        /// The cell.
        letters: String,
        /// Its letters.
        found: usize,
        /// The items.
        expected: usize,
    },
    /// A verdict letter that is not P, F or -.
    #[error("line {line}, column verdicts: '{letter}' is not P, F or -")]
    Verdict {
        /// The line.
        line: usize,
        /// The letter.
        letter: char,
    },
    /// A pass cell that disagrees with the verdicts.
    #[error("line {line}, column pass: '{pass}' disagrees with the verdicts '{letters}'")]
    Pass {
        /// The line.
        line: usize,
        /// The pass cell.
        pass: String,
        /// The verdicts cell.
        letters: String,
    },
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
) -> Result<SampleTable, SampleTableError> {
    let mut lines = text.lines();
    let first = lines.next().ok_or(SampleTableError::Empty)?;
    if first != header {
        return Err(SampleTableError::Header {
            found: first.to_string(),
            expected: header.to_string(),
        });
    }
    let columns = 1 + tolerances + items + 3;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let mut first_sample = None;
    let mut samples = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| SampleTableError::Csv {
            line,
            message: e.to_string(),
        })?;
        if record.len() != columns {
            return Err(SampleTableError::Columns {
                line,
                found: record.len(),
                expected: columns,
            });
        }
        let index: usize = record[0].parse().map_err(|_| SampleTableError::Index {
            line,
            cell: record[0].to_string(),
        })?;
        let expected = first_sample.map_or(index, |f: usize| f + samples.len());
        if index != expected {
            return Err(SampleTableError::NotConsecutive {
                line,
                index,
                expected,
            });
        }
        first_sample.get_or_insert(index);
        let sample = read_row(&record, line, tolerances, items)?;
        samples.push(sample);
    }
    Ok(SampleTable {
        first_sample: first_sample.unwrap_or(0),
        samples,
    })
}

/// One row's sample: its deviations, values (empty: not computed), verdicts and why it
/// made no valve, checked against its `pass` cell.
fn read_row(
    record: &csv::StringRecord,
    line: usize,
    tolerances: usize,
    items: usize,
) -> Result<Sample, SampleTableError> {
    // `empty`: what an empty cell reads as (NaN for a value not computed), or an error.
    let number = |c: usize, empty: Option<f64>| -> Result<f64, SampleTableError> {
        let cell = &record[c];
        let bad = || SampleTableError::Number {
            line,
            column: c + 1,
            cell: cell.to_string(),
        };
        if cell.is_empty() {
            return empty.ok_or_else(bad);
        }
        cell.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)
    };
    let deviations = (1..=tolerances)
        .map(|c| number(c, None))
        .collect::<Result<Vec<_>, _>>()?;
    let values = (1 + tolerances..1 + tolerances + items)
        .map(|c| number(c, Some(f64::NAN)))
        .collect::<Result<Vec<_>, _>>()?;
    let v = 1 + tolerances + items + 1;
    let letters = &record[v];
    if letters.chars().count() != items {
        return Err(SampleTableError::VerdictCount {
            line,
            letters: letters.to_string(),
            found: letters.chars().count(),
            expected: items,
        });
    }
    let verdicts = letters
        .chars()
        .map(|c| match c {
            'P' => Ok(Verdict::Pass),
            'F' => Ok(Verdict::Fail),
            '-' => Ok(Verdict::NotComputed),
            letter => Err(SampleTableError::Verdict { line, letter }),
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
        return Err(SampleTableError::Pass {
            line,
            pass: pass.to_string(),
            letters: letters.to_string(),
        });
    }
    Ok(sample)
}
