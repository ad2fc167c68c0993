//! The base study (SPEC §18.1, the study's §4.4.2): the trapezoid's small base `a` swept
//! at the design's full-open area S_max and σ, each base through the one workflow's
//! stages (statics, closed loop, the whole sheet), with the figures the study chose its
//! base on — worst |Δv|, speed and speed-gain slope at small openings, linearity, the
//! Bode's margins to the templates, small amplitude, the sheet's verdicts — and a stated
//! rule that picks a base: *mixability* (the smallest worst |Δv|) or *control* (the
//! fastest at 10 % opening among the bases inside the mixability band less a margin and
//! inside the templates, then the most linear within 1 % of that speed).

pub mod options;
mod study;

pub use options::{
    BaseRule, BaseStudyOptions, CONTROL_OPENING_PCT, CONTROL_SPEED_SHARE, SLOPE_STEP_PCT,
    SMALL_OPENINGS_PCT,
};
pub use study::{BaseRow, BaseStudy, Pick, SmallOpening, base_study, linearity_pct};
