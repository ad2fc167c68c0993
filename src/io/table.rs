//! The CSV reader under every table the tool reads (references, measured curves,
//! templates, test results). Spreadsheet habits are accepted: `,` or `;` separators, a
//! decimal comma when the separator is `;`, a byte-order mark, `#` comment lines. Columns
//! are chosen by their header names, which carry units; every error names its line.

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
    /// Another column that must be positive and strictly increasing.
    #[error(
        "line {line}: {column} = {value} does not increase (previous {previous}); it must be positive and strictly increasing"
    )]
    ColumnNotIncreasing {
        /// Line number.
        line: usize,
        /// Column name.
        column: &'static str,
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

/// A table read from CSV: column names and numeric rows with their line numbers.
pub(crate) struct Table {
    /// Column names as read.
    pub header: Vec<String>,
    /// Line of the header row.
    pub header_line: usize,
    /// Numeric rows with their line numbers.
    pub rows: Vec<(usize, Vec<f64>)>,
}

/// Reads a numeric table whose columns must all be `allowed` names.
///
/// # Errors
/// [`CsvError`] naming the line.
pub(crate) fn read_table(text: &str, allowed: &[&str]) -> Result<Table, CsvError> {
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
    /// Index of the column `name`.
    ///
    /// # Errors
    /// [`CsvError::MissingColumn`].
    pub(crate) fn column(&self, name: &str) -> Result<usize, CsvError> {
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
