//! What reading a design can fail with: one invalid value ([`FieldError`]), every
//! problem of a design ([`ValidationErrors`]), and a file that does not parse or does not
//! validate ([`DesignError`]).

use std::fmt;

use super::key::DesignKey;

/// One invalid value: `key = value: requirement`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldError {
    /// Its key in the design file, written e.g. `edges.overlap_um[1]`.
    pub key: DesignKey,
    /// The offending value as written.
    pub value: String,
    /// What is allowed, e.g. `must be in 0.1…3 mm`.
    pub requirement: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.key, self.value, self.requirement)
    }
}

/// Every problem found in a design (never empty).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct ValidationErrors(pub Vec<FieldError>);

impl fmt::Display for ValidationErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl ValidationErrors {
    /// The first problem whose key is `key` or, for a key without an index, one of its
    /// array's elements (see [`DesignKey::is_under`]).
    #[must_use]
    pub fn for_key(&self, key: impl Into<DesignKey>) -> Option<&FieldError> {
        let key = key.into();
        self.0.iter().find(|e| e.key.is_under(key))
    }
}

/// Errors of reading a design.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// TOML syntax, a missing table or key, a wrong type or an unknown key.
    #[error("{0}")]
    Parse(String),
    /// A value or combination outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] ValidationErrors),
}
