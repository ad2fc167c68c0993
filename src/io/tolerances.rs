//! The tolerance file (SPEC §16): `[tolerances]` with `KEY = "normal:SD"` |
//! `"uniform:LO,HI"` | `"tnormal:SD,LIMIT"` (the `--tolerance` syntax; deviation from
//! nominal in the key's file unit), and optional `[cost.KEY]` tables with `class`
//! (`"manufacturing"` | `"uncertainty"`) and the cost model `a, b, t_min, t_max` (E18).
//! A missing cost field keeps the shipped value of its parameter. The file is the whole
//! set, in its own order (the order of the Monte Carlo's draws): a parameter it does not
//! name does not deviate.

use std::path::Path;

use crate::analysis::explore::montecarlo::{Dist, Tolerance};
use crate::analysis::explore::tolerances::{
    CostModel, DistError, ToleranceClass, ToleranceEntry, ToleranceSet, ToleranceSetError,
    shipped_cost,
};
use crate::design::Param;

/// A tolerance file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum TolerancesError {
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] super::ReadError),
    /// TOML syntax, an unknown key or a value out of range.
    #[error("invalid tolerance file {path}: {error}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        error: ToleranceTextError,
    },
}

/// Tolerance text that cannot be used: each error names the table, the key and the value
/// that is wrong, and what is expected.
#[derive(Debug, thiserror::Error)]
pub enum ToleranceTextError {
    /// TOML syntax (with its line).
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    /// A table other than `[tolerances]` and `[cost]`.
    #[error("unknown table [{table}]: expected [tolerances] and [cost.KEY]")]
    UnknownTable {
        /// Its name.
        table: String,
    },
    /// No `[tolerances]`.
    #[error("missing [tolerances]: one KEY = \"DIST:…\" per toleranced parameter")]
    MissingTolerances,
    /// `tolerances` that is not a table.
    #[error("[tolerances] must be a table")]
    TolerancesNotTable,
    /// A key that names no numeric design parameter.
    #[error(
        "{table} {key}: not a numeric design parameter (known: {})",
        Param::ALL.map(Param::key).join(", ")
    )]
    NotAParameter {
        /// `[tolerances]` or `[cost]`.
        table: &'static str,
        /// The key given.
        key: String,
    },
    /// A parameter given twice in `[tolerances]`.
    #[error("[tolerances] {param}: given twice")]
    Twice {
        /// The parameter.
        param: Param,
    },
    /// A deviation that is not a string.
    #[error("[tolerances] {param} = {value}: must be a string \"DIST:…\"")]
    NotString {
        /// The parameter.
        param: Param,
        /// The value as written (TOML).
        value: String,
    },
    /// A deviation that is none of its forms.
    #[error("[tolerances] {param} = {error}")]
    Dist {
        /// The parameter.
        param: Param,
        /// What is wrong with it.
        error: DistError,
    },
    /// `cost` that is not a table of tables.
    #[error("[cost] must hold [cost.KEY] tables")]
    CostNotTables,
    /// A cost for a parameter without a tolerance.
    #[error("[cost.\"{param}\"]: {param} has no tolerance in [tolerances]")]
    CostWithoutTolerance {
        /// The parameter.
        param: Param,
    },
    /// `[cost.KEY]` that is not a table.
    #[error("[cost.\"{param}\"] must be a table")]
    CostNotTable {
        /// The parameter.
        param: Param,
    },
    /// A cost field that is not a number.
    #[error("[cost.\"{param}\"] {field} = {value}: must be a number")]
    CostNotNumber {
        /// The parameter.
        param: Param,
        /// The field.
        field: String,
        /// The value as written (TOML).
        value: String,
    },
    /// A class that is neither.
    #[error("[cost.\"{param}\"] class = {value}: must be \"manufacturing\" or \"uncertainty\"")]
    Class {
        /// The parameter.
        param: Param,
        /// The value as written (TOML).
        value: String,
    },
    /// An unknown field of `[cost.KEY]`.
    #[error("[cost.\"{param}\"] {field}: unknown field (expected class, a, b, t_min, t_max)")]
    UnknownCostField {
        /// The parameter.
        param: Param,
        /// The field.
        field: String,
    },
    /// A manufacturing tolerance without a usable cost.
    #[error(transparent)]
    Set(#[from] ToleranceSetError),
}

/// Reads a tolerance set from TOML text.
///
/// # Errors
/// The TOML error (line), or the key, value and allowed range that is wrong.
pub fn from_toml(text: &str) -> Result<ToleranceSet, ToleranceTextError> {
    use ToleranceTextError as E;
    let table: toml::Table = toml::from_str(text)?;
    for key in table.keys() {
        if key != "tolerances" && key != "cost" {
            return Err(E::UnknownTable { table: key.clone() });
        }
    }
    let tolerances = table
        .get("tolerances")
        .ok_or(E::MissingTolerances)?
        .as_table()
        .ok_or(E::TolerancesNotTable)?;
    let mut entries = Vec::new();
    for (key, value) in tolerances {
        let param = param_of(key, "[tolerances]")?;
        if entries
            .iter()
            .any(|e: &ToleranceEntry| e.tolerance.param == param)
        {
            return Err(E::Twice { param });
        }
        let text = value.as_str().ok_or_else(|| E::NotString {
            param,
            value: value.to_string(),
        })?;
        let dist: Dist = text.parse().map_err(|error| E::Dist { param, error })?;
        entries.push(ToleranceEntry::shipped(Tolerance { param, dist }));
    }
    if let Some(cost) = table.get("cost") {
        let cost = cost.as_table().ok_or(E::CostNotTables)?;
        for (key, value) in cost {
            let param = param_of(key, "[cost]")?;
            let entry = entries
                .iter_mut()
                .find(|e| e.tolerance.param == param)
                .ok_or(E::CostWithoutTolerance { param })?;
            let fields = value.as_table().ok_or(E::CostNotTable { param })?;
            apply_cost(entry, fields)?;
        }
    }
    let set = ToleranceSet { entries };
    set.validate()?;
    Ok(set)
}

fn param_of(key: &str, table: &'static str) -> Result<Param, ToleranceTextError> {
    Param::from_key(key).ok_or_else(|| ToleranceTextError::NotAParameter {
        table,
        key: key.to_string(),
    })
}

fn apply_cost(entry: &mut ToleranceEntry, fields: &toml::Table) -> Result<(), ToleranceTextError> {
    use ToleranceTextError as E;
    let param = entry.tolerance.param;
    let mut cost = entry.cost.or_else(|| shipped_cost(param));
    for (field, value) in fields {
        let number = || {
            value
                .as_float()
                .or_else(|| value.as_integer().map(|i| i as f64))
                .ok_or_else(|| E::CostNotNumber {
                    param,
                    field: field.clone(),
                    value: value.to_string(),
                })
        };
        match field.as_str() {
            "class" => {
                entry.class = match value.as_str() {
                    Some("manufacturing") => ToleranceClass::Manufacturing,
                    Some("uncertainty") => ToleranceClass::Uncertainty,
                    _ => {
                        return Err(E::Class {
                            param,
                            value: value.to_string(),
                        });
                    }
                }
            }
            "a" => new_cost(&mut cost).a = number()?,
            "b" => new_cost(&mut cost).b = number()?,
            "t_min" => new_cost(&mut cost).t_min = number()?,
            "t_max" => new_cost(&mut cost).t_max = number()?,
            other => {
                return Err(E::UnknownCostField {
                    param,
                    field: other.to_string(),
                });
            }
        }
    }
    entry.cost = cost;
    Ok(())
}

/// The cost model being read; a parameter without a shipped one starts with every field
/// missing (NaN: named as not finite when the file does not give it).
fn new_cost(cost: &mut Option<CostModel>) -> &mut CostModel {
    cost.get_or_insert(CostModel {
        a: 0.0,
        b: f64::NAN,
        t_min: f64::NAN,
        t_max: f64::NAN,
    })
}

/// Reads a tolerance file.
///
/// # Errors
/// [`TolerancesError`] naming the file and what is wrong.
pub fn load_file(path: &Path) -> Result<ToleranceSet, TolerancesError> {
    let text = super::read_text(path)?;
    from_toml(&text).map_err(|error| TolerancesError::Invalid {
        path: path.display().to_string(),
        error,
    })
}
