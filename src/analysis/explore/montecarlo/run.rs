//! A Monte Carlo run as a stream of rows: the samples are computed on the cores and
//! handed, in index order, to whoever reads them as they finish — the one API the
//! window (a result growing while it runs), the command line's CSV and the shards read
//! ([`stream`]); [`monte_carlo`] collects the whole run.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::analysis::statics::mixability::SpeedReference;
use crate::design::Design;

use super::inputs::McOptions;
use super::result::{McResult, Sample};
use super::sheet::{McError, Prepared, draw_deviations, evaluate_sample, prepare};

/// One finished sample of a run: its index in the whole run (a shard's first sample is
/// `options.first_sample`) and its sheet.
#[derive(Clone, Debug, PartialEq)]
pub struct McRow {
    /// The sample's index in the whole run.
    pub index: usize,
    /// Its deviations, values and verdicts.
    pub sample: Sample,
}

/// How many threads a run computes on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Threads {
    /// Every core (rayon's global pool): the command line.
    #[default]
    All,
    /// A pool of its own of this many threads (at least one): the window leaves a core
    /// to drawing.
    Own(usize),
}

impl Threads {
    /// Every core but one (at least one thread): what the window runs on.
    #[must_use]
    pub fn all_but_one() -> Self {
        let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
        Self::Own(cores.saturating_sub(1).max(1))
    }
}

/// The rows in index order, as the workers finish them (out-of-order ones wait).
struct Ordered {
    rx: Receiver<Result<(usize, Sample), McError>>,
    next: usize,
    end: usize,
    pending: BTreeMap<usize, Sample>,
    error: Option<McError>,
}

impl Iterator for Ordered {
    type Item = McRow;

    fn next(&mut self) -> Option<McRow> {
        loop {
            if self.next >= self.end {
                return None;
            }
            if let Some(sample) = self.pending.remove(&self.next) {
                self.next += 1;
                return Some(McRow {
                    index: self.next - 1,
                    sample,
                });
            }
            match self.rx.recv() {
                Ok(Ok((k, sample))) => {
                    self.pending.insert(k, sample);
                }
                Ok(Err(e)) => {
                    self.error = Some(e);
                    return None;
                }
                // Every worker stopped (cancelled) before the row came.
                Err(_) => return None,
            }
        }
    }
}

/// Runs samples `options.first_sample ..` `+ options.samples` of the run with
/// `options.seed` on `threads`, and hands the rows to `consume` in index order as they
/// finish (on the calling thread, while the workers go on). `progress` counts finished
/// samples; `cancel` stops the workers at their next sample. What `consume` returns is
/// the answer; a row it does not read is not computed further once it returns.
///
/// # Errors
/// [`prepare`]'s (a tolerance the design does not give, limits that make no sense, the
/// nominal's sheet failing), a sample's, the thread pool refused, or
/// [`McError::Cancelled`] when `cancel` stopped the run before `consume` saw every row.
pub fn stream<T>(
    nominal: &Design,
    reference: &SpeedReference,
    options: &McOptions,
    threads: Threads,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
    consume: impl FnOnce(&Prepared, &mut dyn Iterator<Item = McRow>) -> T,
) -> Result<T, McError> {
    let prepared = prepare(nominal, reference, options)?;
    let pool = match threads {
        Threads::All => None,
        Threads::Own(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .thread_name(|k| format!("monte-carlo-{k}"))
                .build()?,
        ),
    };
    let first = options.first_sample;
    let end = first + options.samples;
    // Set once `consume` returned: the workers stop at their next sample.
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let (tx, rx) = channel();
        let prepared_ref = &prepared;
        let done_ref = &done;
        // The workers take the samples one at a time in index order (a bridge, not a
        // split range, whose halves would finish far apart): the rows waiting for an
        // earlier one stay a few, and the stream's memory is flat in the run's size.
        let work = move || {
            let _ = (first..end).par_bridge().try_for_each_with(tx, |tx, k| {
                if cancel.load(Ordering::Relaxed) || done_ref.load(Ordering::Relaxed) {
                    return Err(());
                }
                let deviations = draw_deviations(options.seed, k, &options.tolerances);
                let row = evaluate_sample(
                    nominal,
                    reference,
                    options,
                    prepared_ref,
                    &options.tolerances,
                    deviations,
                );
                let failed = row.is_err();
                progress.fetch_add(1, Ordering::Relaxed);
                // A reader that has gone (it returned) needs no more rows.
                let gone = tx.send(row.map(|s| (k, s))).is_err();
                if failed || gone { Err(()) } else { Ok(()) }
            });
        };
        let workers = scope.spawn(move || match &pool {
            Some(pool) => pool.install(work),
            None => work(),
        });
        let mut rows = Ordered {
            rx,
            next: first,
            end,
            pending: BTreeMap::new(),
            error: None,
        };
        let out = consume(&prepared, &mut rows);
        done.store(true, Ordering::Relaxed);
        let (read_all, error) = (rows.next >= rows.end, rows.error.take());
        drop(rows);
        let _ = workers.join();
        match error {
            Some(e) => Err(e),
            None if !read_all && cancel.load(Ordering::Relaxed) => Err(McError::Cancelled),
            None => Ok(out),
        }
    })
}

/// Collects a run's `rows` into its result; every `every` (when given) `partial` is
/// handed the result so far — the samples `options.first_sample ..` that have come, in
/// index order: a window's result growing while the run goes on.
pub fn collect(
    prepared: &Prepared,
    options: &McOptions,
    rows: &mut dyn Iterator<Item = McRow>,
    every: Option<Duration>,
    partial: &mut dyn FnMut(&McResult),
) -> McResult {
    let mut result = McResult {
        items: prepared.items.clone(),
        samples: Vec::with_capacity(options.samples),
        first_sample: options.first_sample,
        tolerances: options.tolerances.clone(),
        closed_loop: options.closed_loop.clone(),
    };
    let mut last = Instant::now();
    for row in rows {
        result.samples.push(row.sample);
        if let Some(every) = every
            && last.elapsed() >= every
        {
            partial(&result);
            last = Instant::now();
        }
    }
    result
}

/// Runs the Monte Carlo on every core and collects it: samples `options.first_sample ..`
/// `+ options.samples` of the run with `options.seed`. `progress` counts finished
/// samples.
///
/// # Errors
/// As [`stream`]'s.
pub fn monte_carlo(
    nominal: &Design,
    reference: &SpeedReference,
    options: &McOptions,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<McResult, McError> {
    stream(
        nominal,
        reference,
        options,
        Threads::All,
        cancel,
        progress,
        |prepared, rows| collect(prepared, options, rows, None, &mut |_| {}),
    )
}
