//! The specification sheet (SPEC §11) as pass/fail items. Requirements are editable;
//! defaults are the SPEC's. Values are shown in engineering units, as on the sheet.

pub mod declared;
mod declared_items;
mod item;
pub mod limits;
pub mod manufacturing;
pub mod reading_items;
pub mod readings;
mod servo;
mod sheet;

pub use item::{OtherReading, PassChange, SpecItem, ToPass, Verdict, bound_reason};
pub use limits::SpecLimits;
pub use readings::{DeadStrokeReading, ReversibilityReading, SmallAmplitudeReading};
pub use sheet::SheetInputs;
