//! The jack against the spec (SPEC §17, E19): the chamber areas the spec's reversibility
//! loads need at full pressure, beside the design's, and the design's own margin on those
//! items (its reversibility loads in the sheet's reading, SPEC §18).

use crate::analysis::spec::SpecLimits;
use crate::analysis::spec::readings::Reading as _;
use crate::analysis::statics::figures::Figures;
use crate::design::Design;
use crate::model::jack::{JackSizing, JackSizingError, size_jack};
use crate::units::{bar_to_pa, dan_to_n, mm2_to_m2, n_to_dan};

/// The areas the spec needs and the design's, per body.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct JackCheck {
    /// Bodies the spec's loads are shared by.
    pub bodies: u32,
    /// The force each body must give in extension (the spec's reversibility load over
    /// the bodies, daN).
    pub required_extension_dan: f64,
    /// The same in retraction (daN).
    pub required_retraction_dan: f64,
    /// E19's areas for those forces at the design's supply and return.
    pub needed: JackSizing,
    /// The design's areas.
    pub design: JackSizing,
    /// The design's reversibility load in extension (all bodies, in the sheet's reading,
    /// SPEC §18) less the spec's (daN): it passes from −0.05 daN, the sheet's resolution.
    pub margin_extension_dan: f64,
    /// The same in retraction (daN).
    pub margin_retraction_dan: f64,
    /// The reading of the reversibility loads the margins are taken in.
    pub reading: &'static str,
}

impl JackCheck {
    /// Whether a margin meets its limit (at the sheet's 0.05 daN resolution).
    #[must_use]
    pub fn meets(margin_dan: f64) -> bool {
        margin_dan + crate::analysis::spec::limits::REVERSIBILITY_RESOLUTION_DAN >= 0.0
    }
}

/// The check of `design` (its `figures`, per body) against `limits`.
///
/// # Errors
/// E19's: a supply not above the return, or loads that need no area.
pub fn jack_check(
    design: &Design,
    figures: &Figures,
    limits: &SpecLimits,
) -> Result<JackCheck, JackSizingError> {
    let bodies = limits.bodies.max(1);
    let per_body = |total_dan: f64| total_dan / f64::from(bodies);
    let (ext, ret) = (
        per_body(limits.reversibility_extension_min_dan),
        per_body(limits.reversibility_retraction_min_dan),
    );
    let needed = size_jack(
        dan_to_n(ext),
        dan_to_n(ret),
        bar_to_pa(design.supply.supply_bar),
        bar_to_pa(design.supply.return_bar),
    )?;
    // The sheet's own reading of the loads (SPEC §18: the seal-free hydraulic force by
    // default), all bodies.
    let loads = figures
        .reversibility
        .times(f64::from(bodies))
        .read(limits.reversibility_reading);
    Ok(JackCheck {
        bodies,
        required_extension_dan: ext,
        required_retraction_dan: ret,
        needed,
        design: JackSizing {
            s1_m2: mm2_to_m2(design.jack.s1_mm2),
            s2_m2: mm2_to_m2(design.jack.s2_mm2),
        },
        margin_extension_dan: n_to_dan(loads.0) - limits.reversibility_extension_min_dan,
        margin_retraction_dan: n_to_dan(loads.1) - limits.reversibility_retraction_min_dan,
        reading: limits.reversibility_reading.label(),
    })
}
