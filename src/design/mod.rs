//! The design file (TOML, engineering units in the keys), presets and validation.
//!
//! [`Design`] is both what the window edits and what the file holds; [`Design::to_servo`]
//! validates it and converts it to the model's SI [`Servo`](crate::model::Servo) — the
//! only door into the model.

mod errors;
mod file;
mod key;
mod param;
mod param_key;
pub mod presets;
pub mod ranges;
mod redundancy;
mod sections;
mod slot;
mod stability;
mod validate;

pub use errors::{DesignError, FieldError, ValidationErrors};
pub use file::{Design, FORMAT_VERSION};
pub use key::{DesignKey, Field, SlotField, SlotTable};
pub use param::{EdgeIndex, Param, UnknownParam};
pub use redundancy::{
    BackupSection, Body2Section, EdgesOverride, FlowOverride, JackOverride, RestrictionOverride,
    SupplyOverride, TandemSection,
};
pub use sections::{
    DEFAULT_ANCHORAGE_N_PER_MM, DynamicsSection, EdgesSection, FlowSection, FluidSection,
    JackSection, RestrictionSection, StrokeSection, SupplySection,
};
pub use slot::{SlotSection, slot_full_open_area_mm2, slot_large_base_mm};
pub use stability::{CaseInput, CaseSection, StabilitySection, StrokeEnd};
