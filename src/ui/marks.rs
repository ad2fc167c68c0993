//! The slider marks: the invalid parts of the cross-constrained sliders' ranges, computed
//! on the recompute worker for the design panel to draw.

use std::collections::HashMap;

use crate::design::{Design, DesignKey, EdgeIndex, Param};

/// The invalid parts of the cross-constrained sliders' ranges, by design key.
pub type Marks = HashMap<DesignKey, Vec<(f64, f64)>>;

/// The keys whose valid range depends on other parameters (b ≥ 0 and within its range,
/// |overlap| < x_max, supply above return): only these get marks on their track.
const CROSS_CONSTRAINED: [Param; 13] = [
    Param::SlotCount,
    Param::SmallBaseMm,
    Param::LargeBaseMm,
    Param::FullOpenAreaMm2,
    Param::LengthMm,
    Param::Overlap(EdgeIndex::A),
    Param::Overlap(EdgeIndex::B),
    Param::Overlap(EdgeIndex::C),
    Param::Overlap(EdgeIndex::D),
    Param::XMaxMm,
    Param::SupplyBar,
    Param::ReturnBar,
    Param::ClearanceUm,
];

/// Samples per slider for the invalid-range marks.
const MARK_SAMPLES: usize = 48;

/// The invalid parts of the cross-constrained sliders' ranges for `design` (hundreds of
/// validations: the recompute worker runs it, never a frame); `None` as soon as `stop()`
/// says a newer design waits (checked between sliders, so that a drag's next curves
/// never wait for this one's marks).
#[must_use]
pub fn invalid_marks(design: &Design, stop: &dyn Fn() -> bool) -> Option<Marks> {
    let mut marks = Marks::new();
    for p in CROSS_CONSTRAINED {
        if stop() {
            return None;
        }
        if let Some(range) = p.range() {
            let bad = design.invalid_intervals(p, range.min, range.max, MARK_SAMPLES);
            marks.insert(p.into(), bad);
        }
    }
    Some(marks)
}
