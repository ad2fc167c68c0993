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
    CostModel, ToleranceClass, ToleranceEntry, ToleranceSet, shipped_cost,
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
        error: String,
    },
}

/// Reads a tolerance set from TOML text.
///
/// # Errors
/// The TOML error (line), or the key, value and allowed range that is wrong.
pub fn from_toml(text: &str) -> Result<ToleranceSet, String> {
    let table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    for key in table.keys() {
        if key != "tolerances" && key != "cost" {
            return Err(format!(
                "unknown table [{key}]: expected [tolerances] and [cost.KEY]"
            ));
        }
    }
    let tolerances = table
        .get("tolerances")
        .ok_or("missing [tolerances]: one KEY = \"DIST:…\" per toleranced parameter")?
        .as_table()
        .ok_or("[tolerances] must be a table")?;
    let mut entries = Vec::new();
    for (key, value) in tolerances {
        let param = param_of(key, "[tolerances]")?;
        if entries
            .iter()
            .any(|e: &ToleranceEntry| e.tolerance.param == param)
        {
            return Err(format!("[tolerances] {key}: given twice"));
        }
        let text = value
            .as_str()
            .ok_or_else(|| format!("[tolerances] {key} = {value}: must be a string \"DIST:…\""))?;
        let dist: Dist = text
            .parse()
            .map_err(|e: String| format!("[tolerances] {key} = {e}"))?;
        entries.push(ToleranceEntry::shipped(Tolerance { param, dist }));
    }
    if let Some(cost) = table.get("cost") {
        let cost = cost
            .as_table()
            .ok_or("[cost] must hold [cost.KEY] tables")?;
        for (key, value) in cost {
            let param = param_of(key, "[cost]")?;
            let entry = entries
                .iter_mut()
                .find(|e| e.tolerance.param == param)
                .ok_or_else(|| {
                    format!("[cost.\"{key}\"]: {key} has no tolerance in [tolerances]")
                })?;
            let fields = value
                .as_table()
                .ok_or_else(|| format!("[cost.\"{key}\"] must be a table"))?;
            apply_cost(entry, key, fields)?;
        }
    }
    let set = ToleranceSet { entries };
    set.validate()?;
    Ok(set)
}

fn param_of(key: &str, table: &str) -> Result<Param, String> {
    Param::from_key(key).ok_or_else(|| {
        format!(
            "{table} {key}: not a numeric design parameter (known: {})",
            Param::ALL.map(Param::key).join(", ")
        )
    })
}

fn apply_cost(entry: &mut ToleranceEntry, key: &str, fields: &toml::Table) -> Result<(), String> {
    let mut cost = entry.cost.or_else(|| shipped_cost(entry.tolerance.param));
    for (field, value) in fields {
        let number = || {
            value
                .as_float()
                .or_else(|| value.as_integer().map(|i| i as f64))
                .ok_or_else(|| format!("[cost.\"{key}\"] {field} = {value}: must be a number"))
        };
        match field.as_str() {
            "class" => {
                entry.class = match value.as_str() {
                    Some("manufacturing") => ToleranceClass::Manufacturing,
                    Some("uncertainty") => ToleranceClass::Uncertainty,
                    _ => {
                        return Err(format!(
                            "[cost.\"{key}\"] class = {value}: must be \"manufacturing\" or \"uncertainty\""
                        ));
                    }
                }
            }
            "a" => new_cost(&mut cost).a = number()?,
            "b" => new_cost(&mut cost).b = number()?,
            "t_min" => new_cost(&mut cost).t_min = number()?,
            "t_max" => new_cost(&mut cost).t_max = number()?,
            other => {
                return Err(format!(
                    "[cost.\"{key}\"] {other}: unknown field (expected class, a, b, t_min, t_max)"
                ));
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
