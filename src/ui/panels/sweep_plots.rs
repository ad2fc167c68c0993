//! The base study's plots: the speed gain of every base over the reference, one criterion
//! against the small base, the Bodes of the two rules' picks inside the templates.

use egui::Ui;
use egui_plot::{Corner, HoverPosition, Legend, Plot};

use crate::analysis::SpeedReference;
use crate::analysis::base_study::{BaseRow, BaseStudy};
use crate::analysis::dynamics::bode::BodePoint;
use crate::analysis::dynamics::templates::{Limits, Template};
use crate::export::figure::curves::{OPENING_AXIS, template_band};
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, markers, show_recorded, zip};
use crate::ui::plots::opening_plot;
use crate::ui::widgets::hover_parts;
use crate::units::m_s_to_mm_s;

/// The control pick's colour.
const CONTROL: palette::Rgb = palette::PASS;
/// The mixability pick's colour.
const MIXABILITY: palette::Rgb = palette::LEAKAGE;

/// A figure of the base study drawn against the small base.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Criterion {
    /// Worst |Δv| against the reference.
    #[default]
    WorstDv,
    /// Speed at 5 % opening, slower direction.
    Speed5,
    /// Speed at 10 % opening, slower direction (the control rule's figure).
    Speed10,
    /// Speed at 20 % opening, slower direction.
    Speed20,
    /// Speed-gain slope at 10 % opening, extension.
    Slope10,
    /// Linearity.
    Linearity,
    /// Smallest gain margin to the templates.
    GainMargin,
    /// Smallest phase margin to the templates.
    PhaseMargin,
    /// Small-amplitude response.
    SmallAmplitude,
}

impl Criterion {
    /// Every criterion, in the selector's order.
    pub const ALL: [Self; 9] = [
        Self::WorstDv,
        Self::Speed5,
        Self::Speed10,
        Self::Speed20,
        Self::Slope10,
        Self::Linearity,
        Self::GainMargin,
        Self::PhaseMargin,
        Self::SmallAmplitude,
    ];

    /// The axis title with its unit.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::WorstDv => "worst |Δv| vs reference [mm/s]",
            Self::Speed5 => "speed at 5 % opening, slower way [mm/s]",
            Self::Speed10 => "speed at 10 % opening, slower way [mm/s]",
            Self::Speed20 => "speed at 20 % opening, slower way [mm/s]",
            Self::Slope10 => "speed-gain slope at +10 % [(mm/s)/%]",
            Self::Linearity => "linearity: largest deviation from a line [% of full speed]",
            Self::GainMargin => "smallest gain margin to the template [dB]",
            Self::PhaseMargin => "smallest phase margin to the template [deg]",
            Self::SmallAmplitude => "small-amplitude response, p-p [%]",
        }
    }

    /// The unit of the hover readout.
    fn unit(self) -> &'static str {
        match self {
            Self::WorstDv | Self::Speed5 | Self::Speed10 | Self::Speed20 => "mm/s",
            Self::Slope10 => "(mm/s)/%",
            Self::Linearity | Self::SmallAmplitude => "%",
            Self::GainMargin => "dB",
            Self::PhaseMargin => "deg",
        }
    }

    /// The row's value, `None` when not computed.
    #[must_use]
    pub fn of(self, r: &BaseRow) -> Option<f64> {
        let check = r.closed_loop.as_ref().map(|c| &c.check);
        match self {
            Self::WorstDv => Some(r.worst_dv_mm_s),
            Self::Speed5 => Some(r.small_openings[0].slower_mm_s()),
            Self::Speed10 => Some(r.small_openings[1].slower_mm_s()),
            Self::Speed20 => Some(r.small_openings[2].slower_mm_s()),
            Self::Slope10 => Some(r.small_openings[1].extension_slope_mm_s_per_pct),
            Self::Linearity => Some(r.linearity_pct),
            Self::GainMargin => check.and_then(|c| c.worst_gain_margin).map(|g| g.0),
            Self::PhaseMargin => check.and_then(|c| c.worst_phase_margin).map(|p| p.0),
            Self::SmallAmplitude => r.closed_loop.as_ref().map(|c| c.small_amplitude_pct),
        }
    }
}

/// The speed gain of every base over the reference, the two picks drawn thick.
pub fn family_ui(
    ui: &mut Ui,
    study: &BaseStudy,
    reference: &SpeedReference,
    x_max_mm: f64,
    height: f32,
) {
    let n = study.rows.len();
    let first = study.rows.first().map_or(0.0, |r| r.small_base_mm);
    let last = study.rows.last().map_or(0.0, |r| r.small_base_mm);
    let plot = opening_plot(
        "sweep_family",
        "jack speed v [mm/s]",
        "mm/s",
        x_max_mm,
        height,
    );
    let recorder = Recorder::new(
        "Base study: speed gain of every base",
        Axis::linear(OPENING_AXIS),
        Axis::linear("jack speed v [mm/s]"),
    );
    show_recorded(ui, plot, recorder, "speed gains", |plot_ui, rec| {
        let speeds: Vec<f64> = reference
            .speed_m_s
            .iter()
            .map(|v| m_s_to_mm_s(*v))
            .collect();
        rec.add(
            plot_ui,
            Series::dashed(
                format!("reference: {}", reference.name),
                palette::REFERENCE,
                zip(&reference.opening_pct, &speeds),
            ),
        );
        for (k, row) in study.rows.iter().enumerate() {
            // The other bases share one legend entry (a ramp from the smallest, blue, to
            // the largest, red); the hover names each.
            let (name, rgb, width) = match pick_style(study, k) {
                Some((tag, rgb, width)) => {
                    (format!("a = {:.3} mm{tag}", row.small_base_mm), rgb, width)
                }
                None => (
                    format!("bases {first:.2}…{last:.2} mm (blue to red)"),
                    palette::ramp(k, n),
                    1.2,
                ),
            };
            rec.add(
                plot_ui,
                line_of_width(name, rgb, zip(&row.opening_pct, &row.speed_mm_s), width),
            );
        }
    });
}

/// The legend tag, colour and width of row `k` when a rule picked it.
fn pick_style(study: &BaseStudy, k: usize) -> Option<(&'static str, palette::Rgb, f32)> {
    if study.control.row == Some(k) {
        Some((" (control pick)", CONTROL, 3.0))
    } else if study.mixability.row == Some(k) {
        Some((" (mixability pick)", MIXABILITY, 3.0))
    } else {
        None
    }
}

/// One criterion against the small base, the picks marked; the worst |Δv| with the
/// mixability limit and the control rule's band.
pub fn criterion_ui(ui: &mut Ui, study: &BaseStudy, criterion: Criterion, height: f32) {
    let points: Vec<[f64; 2]> = study
        .rows
        .iter()
        .filter_map(|r| criterion.of(r).map(|v| [r.small_base_mm, v]))
        .collect();
    let unit = criterion.unit();
    let plot = Plot::new("sweep_criterion")
        .height(height)
        .x_axis_label("small base a [mm]")
        .y_axis_label(criterion.label())
        .legend(Legend::default().position(Corner::LeftTop))
        .allow_scroll(false)
        .label_formatter(move |pos: &HoverPosition<'_>| {
            let (name, q) = hover_parts(pos);
            Some(format!("{name}\na = {:.3} mm\n{:.3} {unit}", q.x, q.y))
        });
    let recorder = Recorder::new(
        format!("Base study: {}", criterion.label()),
        Axis::linear("small base a [mm]"),
        Axis::linear(criterion.label()),
    );
    show_recorded(ui, plot, recorder, "criterion", |plot_ui, rec| {
        rec.add(
            plot_ui,
            Series::line(criterion.label(), palette::SPEED, points.clone()),
        );
        rec.add(
            plot_ui,
            markers(criterion.label(), palette::SPEED, points, 2.5, true),
        );
        for (pick, name, rgb) in [
            (&study.control, "control pick", CONTROL),
            (&study.mixability, "mixability pick", MIXABILITY),
        ] {
            if let Some(r) = pick.row.map(|k| &study.rows[k])
                && let Some(v) = criterion.of(r)
            {
                rec.add(
                    plot_ui,
                    markers(
                        format!("{name}: a = {:.3} mm", r.small_base_mm),
                        rgb,
                        vec![[r.small_base_mm, v]],
                        6.0,
                        true,
                    ),
                );
            }
        }
        if criterion == Criterion::WorstDv {
            rec.hline(
                plot_ui,
                format!("mixability limit {} mm/s", study.dv_limit_mm_s),
                palette::FAIL,
                study.dv_limit_mm_s,
            );
            let band = study.dv_limit_mm_s - study.dv_margin_mm_s;
            rec.hline(
                plot_ui,
                format!("control band {band} mm/s (limit − margin)"),
                CONTROL,
                band,
            );
        }
    });
}

/// One Bode plot: its id, axis title, unit, the value of a point and the band's edges.
type BodeView = (
    &'static str,
    &'static str,
    &'static str,
    fn(&BodePoint) -> f64,
    fn(&Limits) -> f64,
    fn(&Limits) -> f64,
);

/// The gain and phase of the two picks, each over the template's band.
pub fn picks_bode_ui(ui: &mut Ui, study: &BaseStudy, template: &Template, height: f32) {
    let picks: Vec<(String, palette::Rgb, &[BodePoint])> = [
        (&study.control, "control pick", CONTROL),
        (&study.mixability, "mixability pick", MIXABILITY),
    ]
    .into_iter()
    .filter_map(|(p, name, rgb)| {
        let r = &study.rows[p.row?];
        let c = r.closed_loop.as_ref()?;
        Some((
            format!("{name}: a = {:.3} mm", r.small_base_mm),
            rgb,
            c.points.as_slice(),
        ))
    })
    .collect();
    if picks.is_empty() {
        ui.weak("no pick has a closed loop to draw");
        return;
    }
    let band_name = format!(
        "template: {}{}",
        template.name,
        if template.provisional {
            " (provisional)"
        } else {
            ""
        }
    );
    let views: [BodeView; 2] = [
        (
            "sweep_bode_gain",
            "gain [dB]",
            "dB",
            |p| p.gain_db,
            |l| l.gain_lower_db,
            |l| l.gain_upper_db,
        ),
        (
            "sweep_bode_phase",
            "phase [deg]",
            "deg",
            |p| p.phase_deg,
            |l| l.phase_lower_deg,
            |l| l.phase_upper_deg,
        ),
    ];
    ui.columns(2, |columns| {
        for ((id, label, unit, value, lower, upper), ui) in views.into_iter().zip(columns) {
            let plot = super::bode::bode_plot(id, label, unit, height);
            let recorder = Recorder::new(
                format!("Base study: the picks' Bode {}", &id["sweep_bode_".len()..]),
                Axis::log("frequency [Hz] (log)"),
                Axis::linear(label),
            );
            let name = if id == "sweep_bode_gain" {
                "picks' gain"
            } else {
                "picks' phase"
            };
            show_recorded(ui, plot, recorder, name, |plot_ui, rec| {
                let (xs, lo, hi) = template_band(template, lower, upper);
                rec.add(
                    plot_ui,
                    Series::band(band_name.clone(), palette::BAND, &xs, &lo, &hi),
                );
                for (name, rgb, points) in &picks {
                    let line: Vec<[f64; 2]> =
                        points.iter().map(|q| [q.freq_hz, value(q)]).collect();
                    rec.add(plot_ui, Series::line(name.clone(), *rgb, line));
                }
            });
        }
    });
}
