//! The test bench tool (SPEC §9): the measurement, the model at its openings, the curve fit and its job, the grinding history, the campaign and the grinding method's sensitivity (SPEC §18.1) on workers; the tab's actions.

use crate::analysis::CurveSet;
use crate::analysis::bench::accuracy::BenchAccuracy;
use crate::analysis::bench::asymptotic::{AsymptoticFit, Calibration};
use crate::analysis::bench::fit::{FitParam, FitResult, fit};
use crate::analysis::bench::measured::{CurveError, MeasuredData};
use crate::analysis::bench::sensitivity::{Sensitivity, SensitivityError, grinding_sensitivity};
use crate::design::Design;
use crate::numerics::lm::LmOptions;
use crate::ui::recompute::BenchOutput;
use crate::ui::worker::{Job, Wake};
use std::sync::Arc;

/// One grinding step of the history table.
#[derive(Clone, Debug, PartialEq)]
pub struct GrindStep {
    /// Label (step number and the curve's name).
    pub label: String,
    /// Estimated a+b and c+d (µm).
    pub estimate_um: Option<(f64, f64)>,
    /// Metrology a, b, c, d (µm) of that step, if measured.
    pub metrology_um: Option<[f64; 4]>,
    /// Quality of the asymptotic fit (%).
    pub quality_pct: f64,
}

/// The test bench's data (held by the store): the measurement, the model at its
/// openings, the fit's job and result, the asymptotic fit, the calibration and the
/// grinding history.
#[derive(Default)]
pub struct BenchState {
    /// The loaded measured curves.
    pub measured: Option<Arc<MeasuredData>>,
    /// Loads so far (the recompute pipeline's input revision follows it).
    measured_revision: u64,
    /// The model at the measured openings, of the current design (from the recompute
    /// worker).
    pub model: Option<CurveSet>,
    /// Why the model could not be computed at the measured openings.
    pub model_error: Option<String>,
    /// Model errors against the measurement.
    pub errors: Vec<CurveError>,
    running: Option<Job<FitResult, crate::analysis::bench::fit::FitError>>,
    /// The design the running fit started from: its result's design.
    running_for: Option<Design>,
    /// The last fit and the design it started from.
    pub fit: Option<(Design, FitResult)>,
    /// Why the last fit failed.
    pub fit_message: Option<String>,
    /// The asymptotic fit of the measured (or computed) pressure gain.
    pub asymptotic: Option<AsymptoticFit>,
    /// Offsets calibrated from a metrology.
    pub calibration: Option<Calibration>,
    /// The measurement the calibration was made on (its `measured_revision`).
    calibrated_on: Option<u64>,
    /// Grinding history.
    pub history: Vec<GrindStep>,
    /// The last grinding campaign simulated (SPEC §16), or why it could not be.
    pub campaign: Option<Result<crate::analysis::bench::campaign::Campaign, CampaignRunError>>,
    /// The campaign being simulated, on a worker.
    campaign_job: Option<
        Job<
            crate::analysis::bench::campaign::Campaign,
            crate::analysis::bench::campaign::CampaignError,
        >,
    >,
    /// The grinding method's last sensitivity study (SPEC §18.1) and the design it was
    /// made for, or why it could not be.
    pub sensitivity: Option<Result<(Design, Sensitivity), SensitivityRunError>>,
    /// The study being made, on a worker, and the design it started from.
    sensitivity_job: Option<(Design, Job<Sensitivity, SensitivityError>)>,
}

/// Why the sensitivity study gave no result: its thread could not start, or it failed.
#[derive(Debug, thiserror::Error)]
pub enum SensitivityRunError {
    /// The operating system refused the thread.
    #[error(transparent)]
    Spawn(#[from] crate::ui::worker::SpawnError),
    /// The study's own error, a cancel or a panic.
    #[error("grinding sensitivity: {0}")]
    Job(#[from] crate::ui::worker::JobError<SensitivityError>),
}

/// Why a grinding campaign gave no result: its thread could not start, or the run failed.
#[derive(Debug, thiserror::Error)]
pub enum CampaignRunError {
    /// The operating system refused the thread.
    #[error(transparent)]
    Spawn(#[from] crate::ui::worker::SpawnError),
    /// The campaign's own error, or a panic.
    #[error("grinding campaign: {0}")]
    Job(#[from] crate::ui::worker::JobError<crate::analysis::bench::campaign::CampaignError>),
}

/// What the tab asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum BenchAction {
    /// Pick a measured CSV.
    Load,
    /// Start the fit of these parameters, its ±1σ with this bench accuracy.
    RunFit(Vec<FitParam>, BenchAccuracy),
    /// Cancel the running fit.
    CancelFit,
    /// Put the fitted values in the design.
    ApplyFit,
    /// Calibrate the offsets from this metrology (apparent overlaps a–d, µm).
    Calibrate([f64; 4]),
    /// Record the current step in the history, with its metrology when one was measured
    /// in it.
    AddStep(Option<[f64; 4]>),
    /// Simulate the grinding campaign with these options (SPEC §16).
    Campaign(Box<crate::analysis::bench::campaign::CampaignOptions>),
    /// Study the grinding method's sensitivity for the current design (SPEC §18.1), σ_e
    /// over the shipped tolerances.
    Sensitivity,
}

impl BenchState {
    /// True while a fit runs.
    #[must_use]
    pub fn fitting(&self) -> bool {
        self.running.is_some()
    }

    /// Uses a new measurement (model errors follow from the recompute worker).
    pub fn set_measured(&mut self, data: MeasuredData) {
        self.measured = Some(Arc::new(data));
        self.measured_revision += 1;
        self.model = None;
        self.model_error = None;
        self.errors.clear();
        self.fit = None;
        self.asymptotic = None;
    }

    /// Loads so far: the recompute pipeline recomputes the model when it changes.
    #[must_use]
    pub fn measured_revision(&self) -> u64 {
        self.measured_revision
    }

    /// The measurement, shared with the recompute worker.
    #[must_use]
    pub fn measured_shared(&self) -> Option<Arc<MeasuredData>> {
        self.measured.clone()
    }

    /// The recompute worker's model at the measured openings (of the current design).
    pub fn model_arrived(&mut self, result: Result<BenchOutput, crate::analysis::AnalysisError>) {
        match result {
            Ok(b) => {
                self.errors = b.errors;
                self.model = Some(b.model);
                self.model_error = None;
                self.asymptotic = b.asymptotic;
            }
            Err(e) => {
                self.model_error = Some(format!("the model at the measured openings failed: {e}"));
            }
        }
    }

    /// The fit running now (its progress, its cancel).
    #[must_use]
    pub fn running_fit(&self) -> Option<&Job<FitResult, crate::analysis::bench::fit::FitError>> {
        self.running.as_ref()
    }

    /// Collects a finished fit, tagged with the design it started from.
    pub fn update(&mut self) {
        if let Some(result) = self.running.as_ref().and_then(Job::poll) {
            self.running = None;
            let started_for = self.running_for.take();
            match result {
                Ok(r) => {
                    self.fit_message = None;
                    self.fit = started_for.map(|d| (d, r));
                }
                Err(e) => self.fit_message = Some(e.to_string()),
            }
        }
    }

    /// Starts the fit of `params` on a worker thread.
    pub fn start_fit(
        &mut self,
        design: &Design,
        params: Vec<FitParam>,
        accuracy: BenchAccuracy,
        wake: Wake,
    ) {
        let Some(measured) = self.measured.clone() else {
            self.fit_message = Some("load a measured CSV first".into());
            return;
        };
        self.running_for = Some(design.clone());
        let design = design.clone();
        let options = LmOptions::default();
        let spawned = Job::spawn("fit", options.max_iterations, wake, move |p| {
            fit(&design, &measured, &params, &options, &accuracy, p)
        });
        match spawned {
            Ok(job) => {
                self.fit_message = None;
                self.running = Some(job);
            }
            Err(e) => self.fit_message = Some(e.to_string()),
        }
    }

    /// Starts the grinding campaign on a worker (SPEC §16); the last one stays shown
    /// until it ends.
    pub fn start_campaign(
        &mut self,
        options: crate::analysis::bench::campaign::CampaignOptions,
        wake: Wake,
    ) {
        let spawned = Job::spawn("grinding campaign", options.valves, wake, move |_| {
            crate::analysis::bench::campaign::grinding_campaign(&options)
        });
        match spawned {
            Ok(job) => self.campaign_job = Some(job),
            Err(e) => self.campaign = Some(Err(e.into())),
        }
    }

    /// True while the campaign is simulated.
    #[must_use]
    pub fn simulating(&self) -> bool {
        self.campaign_job.is_some()
    }

    /// Collects a finished campaign.
    pub fn update_campaign(&mut self) {
        if let Some(r) = self.campaign_job.as_ref().and_then(Job::poll) {
            self.campaign_job = None;
            self.campaign = Some(r.map_err(CampaignRunError::from));
        }
    }

    /// Starts the grinding method's sensitivity study of `design` on a worker (SPEC
    /// §18.1), σ_e over the shipped tolerances (the Monte Carlo's defaults); the last
    /// one stays shown until it ends.
    pub fn start_sensitivity(&mut self, design: &Design, wake: Wake) {
        let d = design.clone();
        let total = crate::analysis::bench::sensitivity::curves_needed(design);
        let spawned = Job::spawn("grinding sensitivity", total, wake, move |p| {
            let tolerances = crate::analysis::explore::tolerances::ToleranceSet::default();
            grinding_sensitivity(&d, &tolerances.tolerances(), p)
        });
        match spawned {
            Ok(job) => self.sensitivity_job = Some((design.clone(), job)),
            Err(e) => self.sensitivity = Some(Err(e.into())),
        }
    }

    /// True while the sensitivity study runs.
    #[must_use]
    pub fn studying_sensitivity(&self) -> bool {
        self.sensitivity_job.is_some()
    }

    /// The running sensitivity study's progress (curves solved of all).
    #[must_use]
    pub fn sensitivity_progress(&self) -> Option<(usize, usize)> {
        self.sensitivity_job.as_ref().map(|(_, j)| j.progress())
    }

    /// Collects a finished sensitivity study, tagged with its design.
    pub fn update_sensitivity(&mut self) {
        let Some(r) = self.sensitivity_job.as_ref().and_then(|(_, j)| j.poll()) else {
            return;
        };
        if let Some((design, _)) = self.sensitivity_job.take() {
            self.sensitivity = Some(r.map(|s| (design, s)).map_err(SensitivityRunError::from));
        }
    }

    /// Cancels the running fit: the previous fit stays, the tab says "cancelled".
    pub fn cancel_fit(&mut self) {
        if let Some(job) = &self.running {
            job.cancel();
        }
    }

    /// Calibrates the offsets from a metrology (apparent overlaps, µm) and the current
    /// asymptotic fit.
    pub fn calibrate(&mut self, metrology_um: [f64; 4]) {
        if let Some(f) = &self.asymptotic {
            self.calibration = Some(Calibration::from_metrology(
                f,
                metrology_um.map(crate::units::um_to_m),
            ));
            self.calibrated_on = Some(self.measured_revision);
        }
    }

    /// The estimate's standard uncertainty per pair (m) with the bench's `accuracy`: the
    /// calibrated method's on a later test, the metrology's on the test calibrated on.
    #[must_use]
    pub fn estimate_sd_m(
        &self,
        accuracy: &crate::analysis::bench::accuracy::BenchAccuracy,
    ) -> Option<(f64, f64)> {
        let f = self.asymptotic?;
        if self.calibrated_on == Some(self.measured_revision) {
            let m = accuracy.metrology_sum_sd_m();
            return Some((m, m));
        }
        let sd = |w: f64| accuracy.estimate_sd_m(w, f.supply_pa, f.return_pa);
        Some((sd(f.width_ab_m()), sd(f.width_cd_m())))
    }

    /// Estimated sums (µm) from the calibration and the current fit.
    #[must_use]
    pub fn estimate_um(&self) -> Option<(f64, f64)> {
        let (c, f) = (self.calibration?, self.asymptotic?);
        let (ab, cd) = c.estimate(&f);
        Some((crate::units::m_to_um(ab), crate::units::m_to_um(cd)))
    }

    /// Adds the current step to the history, with `metrology_um` (the one measured in
    /// this step, if any).
    pub fn add_step(&mut self, metrology_um: Option<[f64; 4]>) {
        let Some(f) = self.asymptotic else { return };
        let name = self
            .measured
            .as_ref()
            .map_or("computed", |m| m.name.as_str());
        self.history.push(GrindStep {
            label: format!("step {}: {name}", self.history.len() + 1),
            estimate_um: self.estimate_um(),
            metrology_um,
            quality_pct: f.quality_pct,
        });
    }
}

impl super::WindowTool for BenchState {
    fn name(&self) -> &'static str {
        if self.studying_sensitivity() && !self.fitting() && !self.simulating() {
            "grinding sensitivity"
        } else if self.simulating() && !self.fitting() {
            "grinding campaign"
        } else {
            "curve fit"
        }
    }
    fn poll(&mut self, _: &super::Tick<'_>) -> Vec<super::ToolEvent> {
        self.update();
        self.update_campaign();
        self.update_sensitivity();
        Vec::new()
    }
    fn busy(&self) -> bool {
        self.fitting() || self.simulating() || self.studying_sensitivity()
    }
    fn progress(&self) -> Option<(usize, usize)> {
        self.running
            .as_ref()
            .map(Job::progress)
            .or_else(|| self.campaign_job.as_ref().map(Job::progress))
            .or_else(|| self.sensitivity_progress())
    }
    /// Stops the fit and the sensitivity study (the campaign, a few seconds at most, runs
    /// to its end).
    fn cancel(&mut self) {
        self.cancel_fit();
        if let Some((_, job)) = &self.sensitivity_job {
            job.cancel();
        }
    }
}
