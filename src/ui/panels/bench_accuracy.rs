//! The Test bench's *Bench accuracy* form (SPEC §16, the study's Table 8): the bounds the
//! fit's ±1σ, the asymptotic estimate's ± and the grinding campaign's σ_e carry.

use egui::Ui;

use crate::analysis::bench::accuracy::{ASSUMPTION, BenchAccuracy};

/// The form: pressure and flow (% of full scale), displacement and metrology (µm).
pub fn ui(ui: &mut Ui, a: &mut BenchAccuracy) {
    ui.horizontal_wrapped(|ui| {
        ui.strong("Bench accuracy");
        let field = |ui: &mut Ui, label: &str, v: &mut f64, max: f64, unit: &str| {
            let l = ui.label(label);
            ui.add(
                egui::DragValue::new(v)
                    .range(0.0..=max)
                    .speed(0.01)
                    .max_decimals(3)
                    .suffix(unit),
            )
            .labelled_by(l.id)
            .on_hover_text(ASSUMPTION);
        };
        field(
            ui,
            "pressure accuracy",
            &mut a.pressure_pct_fs,
            BenchAccuracy::MAX_PCT_FS,
            " % FS",
        );
        field(
            ui,
            "flow accuracy",
            &mut a.flow_pct_fs,
            BenchAccuracy::MAX_PCT_FS,
            " % FS",
        );
        field(
            ui,
            "displacement accuracy",
            &mut a.displacement_um,
            BenchAccuracy::MAX_UM,
            " µm",
        );
        field(
            ui,
            "metrology accuracy",
            &mut a.metrology_um,
            BenchAccuracy::MAX_UM,
            " µm",
        );
        if ui
            .small_button("Table 8")
            .on_hover_text("the study's bench: 0.3 % FS, 0.3 % FS, 5 µm, 3 µm")
            .clicked()
        {
            *a = BenchAccuracy::default();
        }
    });
}
