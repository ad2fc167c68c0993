//! The study's declared items (Table 2: the protection filter, the external leakage, the
//! lever and stop loads) and the designer's statements of them (`[declared.<id>]` in the
//! limits file, SPEC §18), with their check. Their rows are built in `declared_items.rs`.

use std::collections::BTreeMap;

/// A designer's statement of a declared item: `[declared.<id>]` in the limits file.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Statement {
    /// What the designer states (the part, the test, the reference).
    pub text: String,
    /// A figure, when the statement has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Its unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

/// The declared items of the study's Table 2: (id, sheet text, the study's requirement).
pub const DECLARED: [(&str, &str, &str); 3] = [
    ("filter", "protection filter", "100 µm (Table 2)"),
    (
        "external_leakage",
        "external leakage",
        "1 drop per 100 full-stroke movements new, 1 per 25 in use (Table 2)",
    ),
    (
        "lever_loads",
        "lever and stop loads",
        "per FAR/JAR (Table 2)",
    ),
];

/// The statements of the declared items, by id.
pub type Statements = BTreeMap<String, Statement>;

/// A statement that names no declared item or says nothing, named with its key.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DeclaredError {
    /// `[declared.<id>]` of no declared item.
    #[error("declared.{id}: not a declared item; must be one of {}", declared_ids().join(" | "))]
    Unknown {
        /// The id given.
        id: String,
    },
    /// A statement with no text.
    #[error("declared.{id}.text = '': must state the part or the test")]
    NoText {
        /// The item's id.
        id: String,
    },
    /// A figure that is not a number.
    #[error("declared.{id}.value = {value}: must be a finite number")]
    NotFinite {
        /// The item's id.
        id: String,
        /// The figure given.
        value: f64,
    },
}

/// The ids of the declared items, in the study's order.
fn declared_ids() -> Vec<&'static str> {
    DECLARED.iter().map(|d| d.0).collect()
}

/// Checks that every statement names a declared item and says something.
///
/// # Errors
/// The first statement that is wrong, named with its key.
pub fn validate(statements: &Statements) -> Result<(), DeclaredError> {
    let ids = declared_ids();
    for (id, s) in statements {
        if !ids.contains(&id.as_str()) {
            return Err(DeclaredError::Unknown { id: id.clone() });
        }
        if s.text.trim().is_empty() {
            return Err(DeclaredError::NoText { id: id.clone() });
        }
        if let Some(value) = s.value
            && !value.is_finite()
        {
            return Err(DeclaredError::NotFinite {
                id: id.clone(),
                value,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_statement_of_no_declared_item_or_of_nothing_is_named() {
        let mut s = Statements::new();
        s.insert(
            "filter".to_string(),
            Statement {
                text: "Pall 100 µm".to_string(),
                value: Some(100.0),
                unit: Some("µm".to_string()),
            },
        );
        assert_eq!(validate(&s), Ok(()));
        s.insert("pump".to_string(), Statement::default());
        assert_eq!(
            validate(&s).unwrap_err().to_string(),
            "declared.pump: not a declared item; must be one of filter | external_leakage | lever_loads"
        );
        s.remove("pump");
        s.insert("lever_loads".to_string(), Statement::default());
        assert!(
            validate(&s)
                .unwrap_err()
                .to_string()
                .starts_with("declared.lever_loads.text")
        );
    }
}
