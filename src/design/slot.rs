//! `[slot]` (SPEC §3, §14): the trapezoid by its bases (or its full-open area), or a
//! general profile `profile_mm = [[s, w], …]` instead; the model's slot of either; and
//! `[slot.chamber2]`, chamber 2's own slot of the adapted valve (SPEC E20).

use serde::{Deserialize, Serialize};

use crate::model::Slot;
use crate::units::mm_to_m;

/// `[slot]`: small base and either the large base or the total full-open area; or a
/// general profile `profile_mm = [[s, w], …]` (SPEC §14) instead of the bases.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SlotFile", into = "SlotFile")]
pub struct SlotSection {
    /// Number of identical slots per edge.
    pub count: u32,
    /// Width at the metering edge `a` (mm); with a profile, its first width.
    pub small_base_mm: f64,
    /// Width at full opening `b` (mm); rectangular slot: equal to `small_base_mm`.
    pub large_base_mm: Option<f64>,
    /// Total full-open area of all slots `S_max` (mm²), SPEC E2.
    pub full_open_area_mm2: Option<f64>,
    /// Slot length `h` (mm); with a profile, its last `s`.
    pub length_mm: f64,
    /// The profile's vertices `[s, w]` (mm), SPEC §14; `None`: the trapezoid.
    pub profile_mm: Option<Vec<[f64; 2]>>,
    /// `[slot.chamber2]`: chamber 2's own slot, metering edges c and d (the adapted
    /// valve, SPEC E20); `None`: this slot meters all four edges. Never nested.
    pub chamber2: Option<Box<SlotSection>>,
}

impl SlotSection {
    /// Makes the slot the rectangle of width `width_mm` (a profile slot becomes a
    /// rectangle of its length).
    pub fn set_rectangle(&mut self, width_mm: f64) {
        self.small_base_mm = width_mm;
        self.large_base_mm = Some(width_mm);
        self.full_open_area_mm2 = None;
        self.profile_mm = None;
    }

    /// Makes the slot the trapezoid of small base `a_mm` and full-open area (all slots)
    /// `area_mm2` (a profile slot becomes a trapezoid of its length).
    pub fn set_trapezoid_by_area(&mut self, a_mm: f64, area_mm2: f64) {
        self.small_base_mm = a_mm;
        self.large_base_mm = None;
        self.full_open_area_mm2 = Some(area_mm2);
        self.profile_mm = None;
    }

    /// Makes the slot the profile through `vertices` `[s, w]` (mm): the bases and the
    /// length follow it (first width, last width, last `s`).
    pub fn set_profile(&mut self, vertices: Vec<[f64; 2]>) {
        self.small_base_mm = vertices.first().map_or(f64::NAN, |v| v[1]);
        self.length_mm = vertices.last().map_or(f64::NAN, |v| v[0]);
        self.large_base_mm = Some(vertices.last().map_or(f64::NAN, |v| v[1]));
        self.full_open_area_mm2 = None;
        self.profile_mm = Some(vertices);
    }

    /// Chamber 2's slot (SPEC E20): its own table, or this one when it has none.
    #[must_use]
    pub fn chamber2_or_shared(&self) -> &SlotSection {
        self.chamber2.as_deref().unwrap_or(self)
    }

    /// This slot with every width multiplied by `factor`, the same count and length, and
    /// no chamber 2 of its own: its open area times `factor` at every opening (E1, §14
    /// are linear in the widths). *Adapt to the jack* (SPEC E20) is `factor = 1/α`.
    #[must_use]
    pub fn with_widths_scaled(&self, factor: f64) -> SlotSection {
        SlotSection {
            count: self.count,
            small_base_mm: self.small_base_mm * factor,
            large_base_mm: self.large_base_mm.map(|b| b * factor),
            full_open_area_mm2: self.full_open_area_mm2.map(|a| a * factor),
            length_mm: self.length_mm,
            profile_mm: self
                .profile_mm
                .as_ref()
                .map(|p| p.iter().map(|v| [v[0], v[1] * factor]).collect()),
            chamber2: None,
        }
    }

    /// The trapezoid (or rectangle) as a two-vertex profile `[[0, a], [h, b]]` (mm).
    #[must_use]
    pub fn as_profile(&self) -> Vec<[f64; 2]> {
        self.profile_mm.clone().unwrap_or_else(|| {
            vec![
                [0.0, self.small_base_mm],
                [self.length_mm, slot_large_base_mm(self)],
            ]
        })
    }
}

/// The `[slot]` table as written: the bases, or a profile (one form, not both).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SlotFile {
    count: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    small_base_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    large_base_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    full_open_area_mm2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    length_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    profile_mm: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    chamber2: Option<Box<SlotFile>>,
}

/// A `[slot]` table that gives no slot: its forms mixed, a field missing, or a
/// `chamber2` table inside chamber 2's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SlotTableError {
    /// `[slot.chamber2]` holding a `chamber2` table of its own.
    #[error(
        "slot.chamber2: a chamber2 table inside [slot.chamber2] is refused (chamber 2 has one slot)"
    )]
    NestedChamber2,
    /// What is wrong with `[slot.chamber2]`.
    #[error("slot.chamber2: {0}")]
    Chamber2(Box<SlotTableError>),
    /// A profile given with the bases, area or length it replaces.
    #[error(
        "slot: profile_mm replaces small_base_mm, large_base_mm, full_open_area_mm2 and length_mm; give one form"
    )]
    ProfileAndBases,
    /// A trapezoid without its small base.
    #[error("missing field `small_base_mm` (or give profile_mm)")]
    MissingSmallBase,
    /// A trapezoid without its length.
    #[error("missing field `length_mm`")]
    MissingLength,
}

impl TryFrom<SlotFile> for SlotSection {
    type Error = SlotTableError;

    fn try_from(mut f: SlotFile) -> Result<Self, SlotTableError> {
        let chamber2 = match f.chamber2.take() {
            Some(c) if c.chamber2.is_some() => return Err(SlotTableError::NestedChamber2),
            Some(c) => Some(Box::new(
                Self::try_from(*c).map_err(|e| SlotTableError::Chamber2(Box::new(e)))?,
            )),
            None => None,
        };
        let mut s = Self::one_table(f)?;
        s.chamber2 = chamber2;
        Ok(s)
    }
}

impl SlotSection {
    /// One table as written, without its `chamber2`.
    fn one_table(f: SlotFile) -> Result<Self, SlotTableError> {
        match f.profile_mm {
            Some(profile) => {
                if f.small_base_mm.is_some()
                    || f.large_base_mm.is_some()
                    || f.full_open_area_mm2.is_some()
                    || f.length_mm.is_some()
                {
                    return Err(SlotTableError::ProfileAndBases);
                }
                let mut s = Self {
                    count: f.count,
                    small_base_mm: f64::NAN,
                    large_base_mm: None,
                    full_open_area_mm2: None,
                    length_mm: f64::NAN,
                    profile_mm: None,
                    chamber2: None,
                };
                s.set_profile(profile);
                Ok(s)
            }
            None => Ok(Self {
                count: f.count,
                small_base_mm: f.small_base_mm.ok_or(SlotTableError::MissingSmallBase)?,
                large_base_mm: f.large_base_mm,
                full_open_area_mm2: f.full_open_area_mm2,
                length_mm: f.length_mm.ok_or(SlotTableError::MissingLength)?,
                profile_mm: None,
                chamber2: None,
            }),
        }
    }
}

impl From<SlotSection> for SlotFile {
    fn from(s: SlotSection) -> Self {
        let chamber2 = s.chamber2.map(|c| Box::new(SlotFile::from(*c)));
        match s.profile_mm {
            Some(profile) => Self {
                count: s.count,
                small_base_mm: None,
                large_base_mm: None,
                full_open_area_mm2: None,
                length_mm: None,
                profile_mm: Some(profile),
                chamber2,
            },
            None => Self {
                count: s.count,
                small_base_mm: Some(s.small_base_mm),
                large_base_mm: s.large_base_mm,
                full_open_area_mm2: s.full_open_area_mm2,
                length_mm: Some(s.length_mm),
                profile_mm: None,
                chamber2,
            },
        }
    }
}

/// The model's slot of a `[slot]` table (SI): the trapezoid, or the profile (SPEC §14).
pub(super) fn model_slot(s: &SlotSection) -> Slot {
    match &s.profile_mm {
        Some(p) => {
            let vertices: Vec<(f64, f64)> =
                p.iter().map(|v| (mm_to_m(v[0]), mm_to_m(v[1]))).collect();
            Slot::from_profile(s.count, crate::model::slot::Profile::new(&vertices))
        }
        None => Slot {
            count: s.count,
            small_base_m: mm_to_m(s.small_base_mm),
            large_base_m: mm_to_m(slot_large_base_mm(s)),
            length_m: mm_to_m(s.length_mm),
            profile: None,
        },
    }
}

/// Chamber 2's own model slot (SPEC E20), when the table has one.
pub(super) fn model_chamber2_slot(s: &SlotSection) -> Option<Slot> {
    s.chamber2.as_deref().map(model_slot)
}

/// Total full-open area of all slots of a table `S_max` (mm²): given, or
/// `n·(a + b)·h/2` (E1 at full opening; for a profile, summed over its segments, §14).
#[must_use]
pub fn slot_full_open_area_mm2(s: &SlotSection) -> f64 {
    use crate::model::slot::trapezoid_area;
    let n = f64::from(s.count);
    if let Some(p) = &s.profile_mm {
        let one: f64 = p
            .windows(2)
            .map(|w| trapezoid_area(w[0][1], w[1][1], w[1][0] - w[0][0]))
            .sum();
        return n * one;
    }
    s.full_open_area_mm2
        .unwrap_or_else(|| n * trapezoid_area(s.small_base_mm, slot_large_base_mm(s), s.length_mm))
}

/// Large base `b` (mm) of a slot table, given or from its full-open area (SPEC E2); NaN
/// when the table gives neither (validation names it).
#[must_use]
pub fn slot_large_base_mm(s: &SlotSection) -> f64 {
    match (s.large_base_mm, s.full_open_area_mm2) {
        (Some(b), _) => b,
        (None, Some(area)) => {
            Slot::large_base_from_area(area, s.count, s.length_mm, s.small_base_mm)
        }
        (None, None) => f64::NAN,
    }
}
