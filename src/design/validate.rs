//! Validation of a [`Design`]: every key against its [`Range`], and the combinations that
//! make no geometry. Each problem names the key, the value and what is allowed.

use std::fmt;

use super::errors::{FieldError, ValidationErrors};
use super::file::{Design, FORMAT_VERSION};
use super::key::{DesignKey, Field, SlotField, SlotTable};
use super::param::Param;
use super::ranges::{self, Range};
use super::redundancy::BackupSection;
use super::sections::FluidSection;
use super::slot::{SlotSection, slot_large_base_mm};
use super::stability::{CaseInput, StabilitySection};

struct Checker(Vec<FieldError>);

impl Checker {
    fn fail(&mut self, key: impl Into<DesignKey>, value: impl fmt::Display, requirement: String) {
        self.0.push(FieldError {
            key: key.into(),
            value: value.to_string(),
            requirement,
        });
    }

    fn range(&mut self, range: &Range, value: f64) -> bool {
        self.range_at(range, range.key, value)
    }

    fn range_at(&mut self, range: &Range, key: DesignKey, value: f64) -> bool {
        if range.contains(value) {
            return true;
        }
        let requirement = if value.is_finite() {
            format!("must be in {}", range.describe())
        } else {
            format!("must be a finite number in {}", range.describe())
        };
        self.fail(key, value, requirement);
        false
    }
}

impl Design {
    /// Checks every value and combination; returns all problems at once.
    ///
    /// # Errors
    /// [`ValidationErrors`] listing each offending key, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ValidationErrors> {
        crate::model::calls::count();
        validate(self)
    }

    /// The parts of `[min, max]` where setting `param` (the others as they are) makes the
    /// design invalid — an error on `param` itself, or on another key that is valid now:
    /// `samples` evenly spaced values, the invalid runs returned as `(from, to)` intervals
    /// (the window marks them on the slider's track).
    #[must_use]
    pub fn invalid_intervals(
        &self,
        param: Param,
        min: f64,
        max: f64,
        samples: usize,
    ) -> Vec<(f64, f64)> {
        let key = DesignKey::from(param);
        // Errors that other values cause already (the slider's own key is never excused).
        let baseline: Vec<DesignKey> = match self.validate() {
            Ok(()) => Vec::new(),
            Err(e) => {
                e.0.into_iter()
                    .map(|f| f.key)
                    .filter(|k| *k != key)
                    .collect()
            }
        };
        let mut trial = self.clone();
        let mut bad_at = |v: f64| {
            param.set(&mut trial, v);
            trial
                .validate()
                .err()
                .is_some_and(|e| e.0.iter().any(|f| !baseline.contains(&f.key)))
        };
        let n = samples.max(2);
        let step = (max - min) / (n - 1) as f64;
        let values: Vec<f64> = (0..n).map(|k| min + step * k as f64).collect();
        let bad: Vec<bool> = values.iter().map(|&v| bad_at(v)).collect();
        // Each change between two samples located by bisection (a 1/1000 of a step).
        let mut edge = |lo: f64, hi: f64, bad_lo: bool| {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..10 {
                let mid = 0.5 * (a + b);
                if bad_at(mid) == bad_lo {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            0.5 * (a + b)
        };
        let mut out: Vec<(f64, f64)> = Vec::new();
        let mut start = bad[0].then_some(min);
        for k in 1..n {
            if bad[k] != bad[k - 1] {
                let x = edge(values[k - 1], values[k], bad[k - 1]);
                match start.take() {
                    Some(s0) => out.push((s0, x)),
                    None => start = Some(x),
                }
            }
        }
        if let Some(s0) = start {
            out.push((s0, max));
        }
        out
    }
}

pub(super) fn validate(d: &Design) -> Result<(), ValidationErrors> {
    let mut c = Checker(Vec::new());
    check_header(d, &mut c);
    check_fluid(d, &mut c);
    check_supply(d, &mut c);
    check_slot(d, &mut c);
    check_edges(d, &mut c);
    check_flow_and_stroke(d, &mut c);
    check_jack(d, &mut c);
    check_dynamics(d, &mut c);
    if let Some(st) = &d.stability {
        check_stability(st, &mut c);
    }
    if let Some(b) = &d.backup {
        check_backup(d, b, &mut c);
    }
    check_tandem(d, &mut c);

    if c.0.is_empty() {
        Ok(())
    } else {
        Err(ValidationErrors(c.0))
    }
}

/// The file's format version and the design's name.
fn check_header(d: &Design, c: &mut Checker) {
    if d.format_version != FORMAT_VERSION {
        c.fail(
            Field::FormatVersion,
            d.format_version,
            format!("must be {FORMAT_VERSION} (this build reads version {FORMAT_VERSION})"),
        );
    }
    if d.name.trim().is_empty() {
        c.fail(Field::Name, "\"\"", "must not be empty".to_string());
    }
}

/// `[fluid]`: a temperature, or a density and a viscosity.
fn check_fluid(d: &Design, c: &mut Checker) {
    let fl = &d.fluid;
    match (fl.temperature_c, fl.density_kg_m3, fl.viscosity_cst) {
        (Some(t), None, None) => {
            c.range(&ranges::TEMPERATURE_C, t);
        }
        (None, Some(rho), Some(nu)) => {
            c.range(&ranges::DENSITY, rho);
            c.range(&ranges::VISCOSITY, nu);
        }
        _ => c.fail(
            Field::Fluid,
            format_fluid(fl),
            "give either temperature_c, or density_kg_m3 and viscosity_cst".to_string(),
        ),
    }
}

/// `[supply]`: the supply and return pressures, the supply above the return.
fn check_supply(d: &Design, c: &mut Checker) {
    let s = &d.supply;
    let supply_ok = c.range(&ranges::SUPPLY_BAR, s.supply_bar);
    let return_ok = c.range(&ranges::RETURN_BAR, s.return_bar);
    if supply_ok && return_ok && s.supply_bar <= s.return_bar {
        c.fail(
            Field::SupplyBar,
            s.supply_bar,
            format!("must be above supply.return_bar = {} bar", s.return_bar),
        );
    }
}

/// `[edges]`: each overlap within the stroke, the radii, the clearance.
fn check_edges(d: &Design, c: &mut Checker) {
    let e = &d.edges;
    let x_max_ok = c.range(&ranges::X_MAX_MM, d.stroke.x_max_mm);
    let x_max_um = d.stroke.x_max_mm * 1000.0;
    for (i, letter) in ['a', 'b', 'c', 'd'].iter().enumerate() {
        let key = DesignKey::of(Field::OverlapUm).at(i);
        let u = e.overlap_um[i];
        if c.range_at(&ranges::OVERLAP_UM, key, u) && x_max_ok && u.abs() >= x_max_um {
            c.fail(
                key,
                u,
                format!("edge {letter}: |overlap| must be below the stroke x_max = {x_max_um} µm"),
            );
        }
        c.range_at(
            &ranges::RADIUS_UM,
            DesignKey::of(Field::RadiusUm).at(i),
            e.radius_um[i],
        );
    }
    c.range(&ranges::CLEARANCE_UM, e.diametral_clearance_um);
}

/// `[flow]`, `[restriction]`, `[stroke]`: the discharge coefficients, the restriction,
/// the lever, the jet angle, the spool friction.
fn check_flow_and_stroke(d: &Design, c: &mut Checker) {
    c.range(&ranges::CQ, d.flow.cq);
    c.range(&ranges::LAMBDA_T, d.flow.lambda_t);
    c.range(&ranges::DIAMETER_MM, d.restriction.diameter_mm);
    if let Some(cq) = d.restriction.cq {
        c.range_at(&ranges::CQ, Field::RestrictionCq.into(), cq);
    }
    c.range(&ranges::LEVER_RATIO, d.stroke.lever_ratio);
    c.range(&ranges::JET_ANGLE_DEG, d.flow.jet_angle_deg);
    c.range(&ranges::SPOOL_FRICTION_N, d.stroke.spool_friction_n);
}

/// `[jack]`: the areas, the seal frictions, the load.
fn check_jack(d: &Design, c: &mut Checker) {
    let j = &d.jack;
    c.range(&ranges::S1_MM2, j.s1_mm2);
    c.range(&ranges::S2_MM2, j.s2_mm2);
    c.range(&ranges::FRICTION_EXT_N, j.friction_ext_n);
    c.range(&ranges::FRICTION_RET_N, j.friction_ret_n);
    c.range(&ranges::LOAD_N, j.load_n);
}

/// `[dynamics]`, when given.
fn check_dynamics(d: &Design, c: &mut Checker) {
    if let Some(dy) = &d.dynamics {
        c.range(&ranges::BULK_MODULUS_BAR, dy.bulk_modulus_bar);
        c.range(&ranges::DEAD_VOLUME_CM3, dy.dead_volume_cm3);
        c.range(&ranges::STROKE_HALF_MM, dy.stroke_half_mm);
        c.range(&ranges::MASS_KG, dy.mass_kg);
        c.range(&ranges::FRICTION_SMOOTHING_MM_S, dy.friction_smoothing_mm_s);
        c.range(&ranges::SPRING_N_PER_MM, dy.spring_n_per_mm);
        c.range(&ranges::SUPPLY_VOLUME_CM3, dy.supply_volume_cm3);
        c.range(&ranges::LEVER_BACKLASH_UM, dy.lever_backlash_um);
        if let Some(k) = dy.anchorage_stiffness_n_per_mm {
            c.range(&ranges::ANCHORAGE_N_PER_MM, k);
        }
        c.range(&ranges::END_STOP_N_PER_MM, dy.end_stop_stiffness_n_per_mm);
    }
}

/// `[tandem]`: the desynchronisation, and body 2's own values named as its keys.
fn check_tandem(d: &Design, c: &mut Checker) {
    if let Some(t) = &d.tandem {
        c.range(&ranges::DESYNC_UM, t.desync_um);
        if t.body2.is_some() {
            // Body 2's own values, named as its keys.
            if let Err(e) = validate(&d.body2()) {
                for f in e.0 {
                    if f.key.field.body2_overridable() {
                        c.0.push(FieldError {
                            key: f.key.of_body2(),
                            ..f
                        });
                    } else if f.key.field.is_backup() {
                        // The one back-up stage serves both bodies: it must suit body 2's
                        // own overlaps too.
                        c.0.push(FieldError {
                            requirement: format!(
                                "{} (body 2's, with its tandem.body2.edges)",
                                f.requirement
                            ),
                            ..f
                        });
                    }
                }
            }
        }
    }
}

/// `[backup]`: each safety overlap at least the primary's (the back-up spool must not
/// open before the main spool), radii, clearance, its slot, stroke and spring box.
fn check_backup(d: &Design, b: &BackupSection, c: &mut Checker) {
    for (i, letter) in ['a', 'b', 'c', 'd'].iter().enumerate() {
        let key = DesignKey::of(Field::BackupOverlapUm).at(i);
        let u = b.overlap_um[i];
        let primary = d.edges.overlap_um[i];
        if c.range_at(&ranges::BACKUP_OVERLAP_UM, key, u) && u < primary {
            c.fail(
                key,
                u,
                format!(
                    "edge {letter}: must be at least the primary overlap edges.overlap_um[{i}] = {primary} µm"
                ),
            );
        }
        c.range_at(
            &ranges::RADIUS_UM,
            DesignKey::of(Field::BackupRadiusUm).at(i),
            b.radius_um[i],
        );
    }
    c.range_at(
        &ranges::CLEARANCE_UM,
        Field::BackupClearanceUm.into(),
        b.diametral_clearance_um,
    );
    if let Some(slot) = &b.slot {
        check_slot_table(SlotTable::Backup, slot, c);
    }
    if let Some(y) = b.stroke_mm {
        c.range(&ranges::BACKUP_STROKE_MM, y);
    }
    c.range(&ranges::SPRING_PRELOAD_N, b.spring_preload_n);
    c.range(&ranges::SPRING_RATE_N_PER_MM, b.spring_rate_n_per_mm);
}

fn check_slot(d: &Design, c: &mut Checker) {
    check_slot_table(SlotTable::Slot, &d.slot, c);
}

/// A `[slot]`-like table and its `chamber2` (SPEC E20), each key named under `table`.
fn check_slot_table(table: SlotTable, s: &SlotSection, c: &mut Checker) {
    check_one_slot_table(table, s, c);
    if let Some(chamber2) = &s.chamber2 {
        let table = table.chamber2();
        if chamber2.chamber2.is_some() {
            c.fail(
                DesignKey::slot(table, SlotField::Table),
                "a chamber2 table inside it",
                "chamber 2 has one slot; remove the nested table".to_string(),
            );
        }
        check_one_slot_table(table, chamber2, c);
    }
}

fn check_one_slot_table(table: SlotTable, s: &SlotSection, c: &mut Checker) {
    let key = |k: SlotField| DesignKey::slot(table, k);
    if let Some(p) = &s.profile_mm {
        c.range_at(
            &ranges::SLOT_COUNT,
            key(SlotField::Count),
            f64::from(s.count),
        );
        check_profile(key(SlotField::ProfileMm), p, c);
        return;
    }
    let count_ok = c.range_at(
        &ranges::SLOT_COUNT,
        key(SlotField::Count),
        f64::from(s.count),
    );
    let a_ok = c.range_at(
        &ranges::SMALL_BASE_MM,
        key(SlotField::SmallBaseMm),
        s.small_base_mm,
    );
    let h_ok = c.range_at(&ranges::LENGTH_MM, key(SlotField::LengthMm), s.length_mm);
    match (s.large_base_mm, s.full_open_area_mm2) {
        (Some(b), None) => {
            c.range_at(&ranges::LARGE_BASE_MM, key(SlotField::LargeBaseMm), b);
        }
        (None, Some(area)) => {
            if c.range_at(
                &ranges::FULL_OPEN_AREA_MM2,
                key(SlotField::FullOpenAreaMm2),
                area,
            ) && count_ok
                && a_ok
                && h_ok
            {
                // SPEC E2: b = 2·S_max/(n·h) − a must be ≥ 0 (and within its range).
                let b = slot_large_base_mm(s);
                let n = f64::from(s.count);
                let min_area = n * s.small_base_mm * s.length_mm / 2.0;
                let max_area =
                    n * (s.small_base_mm + ranges::LARGE_BASE_MM.max) * s.length_mm / 2.0;
                if !ranges::LARGE_BASE_MM.contains(b) {
                    c.fail(
                        key(SlotField::FullOpenAreaMm2),
                        area,
                        format!(
                            "gives large base b = {b:.4} mm (SPEC E2), outside {}; with \
                             count = {}, small_base_mm = {}, length_mm = {} the area must be \
                             in {min_area:.4}…{max_area:.4} mm²",
                            ranges::LARGE_BASE_MM.describe(),
                            s.count,
                            s.small_base_mm,
                            s.length_mm
                        ),
                    );
                }
            }
        }
        (Some(_), Some(_)) => c.fail(
            key(SlotField::Table),
            "large_base_mm and full_open_area_mm2",
            "give one of large_base_mm or full_open_area_mm2, not both".to_string(),
        ),
        (None, None) => c.fail(
            key(SlotField::Table),
            "neither large_base_mm nor full_open_area_mm2",
            "give large_base_mm or full_open_area_mm2".to_string(),
        ),
    }
}

/// A profile slot, SPEC §14: 2…9 vertices `[s, w]`, `s` strictly increasing from 0 to
/// the slot length h (within its range), widths in 0…(the large base's maximum), some area.
fn check_profile(key: DesignKey, p: &[[f64; 2]], c: &mut Checker) {
    let max = crate::model::slot::MAX_PROFILE_VERTICES;
    if !(2..=max).contains(&p.len()) {
        c.fail(
            key,
            format!("{} vertices", p.len()),
            format!("must have 2…{max} vertices [s, w] (mm)"),
        );
        return;
    }
    let at = |j: usize| key.at(j);
    let shown = |v: &[f64; 2]| format!("[{}, {}]", v[0], v[1]);
    for (j, v) in p.iter().enumerate() {
        if !(v[0].is_finite() && v[1].is_finite()) {
            c.fail(
                at(j),
                shown(v),
                "must be finite numbers [s, w] (mm)".to_string(),
            );
            continue;
        }
        if j == 0 && v[0] != 0.0 {
            c.fail(
                at(j),
                shown(v),
                "the first vertex is at s = 0 (the metering edge)".to_string(),
            );
        }
        if j > 0 && v[0] <= p[j - 1][0] {
            c.fail(
                at(j),
                shown(v),
                format!(
                    "s must increase: the previous vertex is at s = {} mm",
                    p[j - 1][0]
                ),
            );
        }
        if !(0.0..=ranges::LARGE_BASE_MM.max).contains(&v[1]) {
            c.fail(
                at(j),
                shown(v),
                format!("width must be in 0…{} mm", ranges::LARGE_BASE_MM.max),
            );
        }
    }
    let last = p.len() - 1;
    let h = p[last][0];
    if h.is_finite() && !ranges::LENGTH_MM.contains(h) {
        c.fail(
            at(last),
            shown(&p[last]),
            format!(
                "the last s is the slot length h: must be in {}",
                ranges::LENGTH_MM.describe()
            ),
        );
    }
    let area: f64 = p
        .windows(2)
        .map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0]))
        .sum();
    if area.is_finite() && area <= 0.0 {
        c.fail(key, "no area", "some width must be above 0".to_string());
    }
}

fn format_fluid(f: &FluidSection) -> String {
    let mut parts = Vec::new();
    if let Some(t) = f.temperature_c {
        parts.push(format!("temperature_c = {t}"));
    }
    if let Some(r) = f.density_kg_m3 {
        parts.push(format!("density_kg_m3 = {r}"));
    }
    if let Some(n) = f.viscosity_cst {
        parts.push(format!("viscosity_cst = {n}"));
    }
    if parts.is_empty() {
        "{}".to_string()
    } else {
        format!("{{ {} }}", parts.join(", "))
    }
}

/// `[stability]`: every factor and case within its range, at least one of each.
fn check_stability(st: &StabilitySection, c: &mut Checker) {
    let lists = [
        (
            Field::AnchorageFactors,
            &st.anchorage_factors,
            &ranges::STABILITY_FACTOR,
        ),
        (
            Field::MassFactors,
            &st.mass_factors,
            &ranges::STABILITY_FACTOR,
        ),
        (
            Field::LoadFractions,
            &st.load_fractions,
            &ranges::STABILITY_LOAD_FRACTION,
        ),
    ];
    for (field, values, range) in lists {
        if values.is_empty() {
            c.fail(field, "[]", "must hold at least one value".to_string());
        }
        for (i, &v) in values.iter().enumerate() {
            c.range_at(range, DesignKey::of(field).at(i), v);
        }
    }
    c.range(&ranges::STABILITY_HOLD_S, st.hold_s);
    if st.cases.is_empty() {
        c.fail(
            Field::Cases,
            "[]",
            "must hold at least one case".to_string(),
        );
    }
    for (i, case) in st.cases.iter().enumerate() {
        let key = |field: Field| DesignKey::of(field).at(i);
        if case.name.trim().is_empty() {
            c.fail(
                key(Field::CaseName),
                "\"\"",
                "must not be empty".to_string(),
            );
        }
        match case.input {
            CaseInput::Step {
                amplitude_mm,
                rise_s,
            } => {
                c.range_at(
                    &ranges::CASE_AMPLITUDE_MM,
                    key(Field::CaseAmplitudeMm),
                    amplitude_mm.abs(),
                );
                c.range_at(&ranges::CASE_RISE_S, key(Field::CaseRiseS), rise_s);
            }
            CaseInput::Sine {
                amplitude_mm,
                freq_hz,
                cycles,
            } => {
                c.range_at(
                    &ranges::CASE_AMPLITUDE_MM,
                    key(Field::CaseAmplitudeMm),
                    amplitude_mm.abs(),
                );
                c.range_at(&ranges::CASE_FREQ_HZ, key(Field::CaseFreqHz), freq_hz);
                c.range_at(
                    &ranges::CASE_CYCLES,
                    key(Field::CaseCycles),
                    f64::from(cycles),
                );
            }
            CaseInput::Stop { beyond_mm, .. } => {
                c.range_at(&ranges::CASE_BEYOND_MM, key(Field::CaseBeyondMm), beyond_mm);
            }
        }
    }
}
