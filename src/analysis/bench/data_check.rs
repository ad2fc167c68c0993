//! Checks of bench data built in code (the readers check the files; a test, the window
//! or a library caller may build the structs from their public fields): the fields of a
//! table agree in length, its values are finite, its abscissa increases and stays in
//! range. Each error names the data, the field, the value and what is allowed.

/// Bench data that a fit cannot use.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DataError {
    /// A field with another number of values than the table's rows.
    #[error("{data}: {field} has {len} values, {rows_field} has {rows}: one per row")]
    Length {
        /// What the data is (`servo speeds 'bench'`).
        data: String,
        /// The field.
        field: &'static str,
        /// Its values.
        len: usize,
        /// The field that sets the rows.
        rows_field: &'static str,
        /// The rows.
        rows: usize,
    },
    /// Too few rows.
    #[error("{data}: {rows} rows: at least {min} are needed")]
    TooFew {
        /// What the data is.
        data: String,
        /// The rows.
        rows: usize,
        /// The fewest allowed.
        min: usize,
    },
    /// A value that is not finite.
    #[error("{data}: {field}[{index}] = {value}: must be finite")]
    NotFinite {
        /// What the data is.
        data: String,
        /// The field.
        field: &'static str,
        /// The row (0-based).
        index: usize,
        /// The value.
        value: f64,
    },
    /// An abscissa that does not increase by at least its step.
    #[error(
        "{data}: {field}[{index}] = {value} after {previous}: must increase by at least {min_step} {unit} from row to row"
    )]
    NotIncreasing {
        /// What the data is.
        data: String,
        /// The field.
        field: &'static str,
        /// The row (0-based).
        index: usize,
        /// The value.
        value: f64,
        /// The row before's.
        previous: f64,
        /// The smallest step allowed (0: strictly increasing).
        min_step: f64,
        /// The field's unit.
        unit: &'static str,
    },
    /// A value out of its range.
    #[error("{data}: {field}[{index}] = {value}: must be in {min}…{max} {unit}")]
    OutOfRange {
        /// What the data is.
        data: String,
        /// The field.
        field: &'static str,
        /// The row (0-based).
        index: usize,
        /// The value.
        value: f64,
        /// Allowed range.
        min: f64,
        /// Allowed range.
        max: f64,
        /// The field's unit.
        unit: &'static str,
    },
}

/// The checks of one table, named `data` in its errors.
pub(crate) struct Table<'a> {
    /// What the data is, e.g. `servo speeds 'bench'`.
    pub data: &'a str,
    /// The field that sets the rows.
    pub rows_field: &'static str,
    /// The rows.
    pub rows: usize,
}

impl Table<'_> {
    /// At least `min` rows.
    pub fn at_least(&self, min: usize) -> Result<(), DataError> {
        if self.rows < min {
            return Err(DataError::TooFew {
                data: self.data.to_string(),
                rows: self.rows,
                min,
            });
        }
        Ok(())
    }

    /// `field` has one value per row.
    pub fn one_per_row(&self, field: &'static str, len: usize) -> Result<(), DataError> {
        if len != self.rows {
            return Err(DataError::Length {
                data: self.data.to_string(),
                field,
                len,
                rows_field: self.rows_field,
                rows: self.rows,
            });
        }
        Ok(())
    }

    /// `field` has one finite value per row.
    pub fn finite(&self, field: &'static str, values: &[f64]) -> Result<(), DataError> {
        self.one_per_row(field, values.len())?;
        match values.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(DataError::NotFinite {
                data: self.data.to_string(),
                field,
                index,
                value: values[index],
            }),
            None => Ok(()),
        }
    }

    /// `field` is finite and increases by at least `min_step` (`unit`) from row to row
    /// (strictly when `min_step` is 0).
    pub fn increasing(
        &self,
        field: &'static str,
        values: &[f64],
        min_step: f64,
        unit: &'static str,
    ) -> Result<(), DataError> {
        self.finite(field, values)?;
        match (1..values.len()).find(|&k| {
            let step = values[k] - values[k - 1];
            step <= 0.0 || step < min_step
        }) {
            Some(index) => Err(DataError::NotIncreasing {
                data: self.data.to_string(),
                field,
                index,
                value: values[index],
                previous: values[index - 1],
                min_step,
                unit,
            }),
            None => Ok(()),
        }
    }

    /// Every value of `field` within `min…max` (`unit`).
    pub fn within(
        &self,
        field: &'static str,
        values: &[f64],
        (min, max): (f64, f64),
        unit: &'static str,
    ) -> Result<(), DataError> {
        match values.iter().position(|v| !(min..=max).contains(v)) {
            Some(index) => Err(DataError::OutOfRange {
                data: self.data.to_string(),
                field,
                index,
                value: values[index],
                min,
                max,
                unit,
            }),
            None => Ok(()),
        }
    }
}
