//! `[slot]` (SPEC §3, §14): the trapezoid by its bases (or its full-open area), or a
//! general profile `profile_mm = [[s, w], …]` instead; the model's slot of either.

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
}

impl TryFrom<SlotFile> for SlotSection {
    type Error = String;

    fn try_from(f: SlotFile) -> Result<Self, String> {
        match f.profile_mm {
            Some(profile) => {
                if f.small_base_mm.is_some()
                    || f.large_base_mm.is_some()
                    || f.full_open_area_mm2.is_some()
                    || f.length_mm.is_some()
                {
                    return Err("slot: profile_mm replaces small_base_mm, large_base_mm, full_open_area_mm2 and length_mm; give one form".into());
                }
                let mut s = Self {
                    count: f.count,
                    small_base_mm: f64::NAN,
                    large_base_mm: None,
                    full_open_area_mm2: None,
                    length_mm: f64::NAN,
                    profile_mm: None,
                };
                s.set_profile(profile);
                Ok(s)
            }
            None => Ok(Self {
                count: f.count,
                small_base_mm: f
                    .small_base_mm
                    .ok_or("missing field `small_base_mm` (or give profile_mm)")?,
                large_base_mm: f.large_base_mm,
                full_open_area_mm2: f.full_open_area_mm2,
                length_mm: f.length_mm.ok_or("missing field `length_mm`")?,
                profile_mm: None,
            }),
        }
    }
}

impl From<SlotSection> for SlotFile {
    fn from(s: SlotSection) -> Self {
        match s.profile_mm {
            Some(profile) => Self {
                count: s.count,
                small_base_mm: None,
                large_base_mm: None,
                full_open_area_mm2: None,
                length_mm: None,
                profile_mm: Some(profile),
            },
            None => Self {
                count: s.count,
                small_base_mm: Some(s.small_base_mm),
                large_base_mm: s.large_base_mm,
                full_open_area_mm2: s.full_open_area_mm2,
                length_mm: Some(s.length_mm),
                profile_mm: None,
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
