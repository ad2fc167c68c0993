//! Quadratic response surfaces in coded variables by least squares, with R², adjusted R²
//! and the ANOVA (F test of the regression and of each term).

use nalgebra::{DMatrix, DVector};

use super::plan::Factor;

/// One term of the quadratic model in coded variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// The constant.
    Intercept,
    /// `x_i`.
    Linear(usize),
    /// `x_i²`.
    Square(usize),
    /// `x_i·x_j`.
    Interaction(usize, usize),
}

impl Term {
    fn eval(self, x: &[f64]) -> f64 {
        match self {
            Self::Intercept => 1.0,
            Self::Linear(i) => x[i],
            Self::Square(i) => x[i] * x[i],
            Self::Interaction(i, j) => x[i] * x[j],
        }
    }

    /// Readable name with factor keys.
    #[must_use]
    pub fn name(self, factors: &[Factor]) -> String {
        let k = |i: usize| factors.get(i).map_or("?", |f| f.param.key());
        match self {
            Self::Intercept => "1".into(),
            Self::Linear(i) => k(i).into(),
            Self::Square(i) => format!("{}²", k(i)),
            Self::Interaction(i, j) => format!("{}·{}", k(i), k(j)),
        }
    }
}

/// Why a term of the full quadratic model is not in a surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DropReason {
    /// A square of a factor with fewer than three distinct levels: not estimable.
    TwoLevels,
    /// Aliased with the terms before it on these runs (the design matrix gains no rank).
    Aliased,
}

impl DropReason {
    /// Said in words.
    #[must_use]
    pub fn text(self) -> &'static str {
        match self {
            Self::TwoLevels => "its factor has fewer than three levels",
            Self::Aliased => "aliased with the other terms on these runs",
        }
    }
}

/// A row of the ANOVA table.
#[derive(Clone, Debug, PartialEq)]
pub struct AnovaRow {
    /// Source: regression, residual, total.
    pub source: &'static str,
    /// Degrees of freedom.
    pub df: usize,
    /// Sum of squares.
    pub ss: f64,
    /// Mean square (None for the total).
    pub ms: Option<f64>,
    /// F statistic (regression only).
    pub f: Option<f64>,
    /// p-value of F (regression only, needs residual degrees of freedom).
    pub p: Option<f64>,
}

/// A fitted quadratic response surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Terms of the model (square terms only for factors with three or more levels).
    pub terms: Vec<Term>,
    /// Coefficients (coded variables).
    pub coefficients: Vec<f64>,
    /// Coefficient of determination.
    pub r2: f64,
    /// Adjusted R² (NaN without residual degrees of freedom).
    pub adjusted_r2: f64,
    /// The ANOVA table.
    pub anova: Vec<AnovaRow>,
    /// Runs used (rows with a finite response).
    pub runs_used: usize,
    /// The full quadratic model's terms this surface cannot estimate, and why.
    pub dropped: Vec<(Term, DropReason)>,
}

impl Surface {
    /// Prediction at coded `x`.
    #[must_use]
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .zip(&self.coefficients)
            .map(|(t, c)| c * t.eval(x))
            .sum()
    }
}

/// Fits the full quadratic model to coded runs `x` and responses `y` by least squares
/// (SVD, so that a plan too small for some terms still fits the rest). Rows whose response
/// is NaN are left out.
#[must_use]
pub fn fit_quadratic(factors: &[Factor], x: &[Vec<f64>], y: &[f64]) -> Surface {
    let rows: Vec<usize> = (0..y.len().min(x.len()))
        .filter(|&r| y[r].is_finite())
        .collect();
    let (terms, dropped) = estimable_terms(factors, x, &rows);
    let n = rows.len();
    let p = terms.len();
    let a = DMatrix::from_fn(n, p, |r, c| terms[c].eval(&x[rows[r]]));
    let b = DVector::from_iterator(n, rows.iter().map(|&r| y[r]));
    let coefficients: Vec<f64> = a
        .clone()
        .svd(true, true)
        .solve(&b, 1e-10)
        .map_or_else(|_| vec![0.0; p], |c| c.iter().copied().collect());
    let mean = if n > 0 { b.sum() / n as f64 } else { 0.0 };
    let fitted = &a * DVector::from_vec(coefficients.clone());
    let ss_total: f64 = b.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = b
        .iter()
        .zip(fitted.iter())
        .map(|(v, f)| (v - f).powi(2))
        .sum();
    let ss_reg = (ss_total - ss_res).max(0.0);
    let rank = a.rank(1e-9 * a.norm().max(1.0));
    let df_reg = rank.saturating_sub(1);
    let df_res = n.saturating_sub(rank);
    // A response constant to round-off (a dead stroke per side that no factor moves) is
    // fitted exactly by the intercept: R² 1, not the ratio of two round-off sums.
    let constant = ss_total <= n as f64 * (1e-12 * mean.abs()).powi(2);
    let r2 = if ss_total > 0.0 && !constant {
        1.0 - ss_res / ss_total
    } else {
        1.0
    };
    let adjusted_r2 = if constant {
        1.0
    } else if df_res > 0 && n > 1 {
        1.0 - (ss_res / df_res as f64) / (ss_total / (n - 1) as f64).max(f64::MIN_POSITIVE)
    } else {
        f64::NAN
    };
    let ms_reg = (df_reg > 0 && !constant).then(|| ss_reg / df_reg as f64);
    let ms_res = (df_res > 0).then(|| ss_res / df_res as f64);
    let f = ms_reg
        .zip(ms_res)
        .and_then(|(r, e)| (e > 0.0).then(|| r / e));
    let p_value = f.and_then(|f| {
        use statrs::distribution::{ContinuousCDF, FisherSnedecor};
        FisherSnedecor::new(df_reg as f64, df_res as f64)
            .ok()
            .map(|d| 1.0 - d.cdf(f))
    });
    Surface {
        terms,
        coefficients,
        r2,
        adjusted_r2,
        anova: vec![
            AnovaRow {
                source: "regression",
                df: df_reg,
                ss: ss_reg,
                ms: ms_reg,
                f,
                p: p_value,
            },
            AnovaRow {
                source: "residual",
                df: df_res,
                ss: ss_res,
                ms: ms_res,
                f: None,
                p: None,
            },
            AnovaRow {
                source: "total",
                df: n.saturating_sub(1),
                ss: ss_total,
                ms: None,
                f: None,
                p: None,
            },
        ],
        runs_used: n,
        dropped,
    }
}

/// The terms of the full quadratic model these runs can estimate: the intercept, each
/// factor's linear term, its square when it has three levels or more, every interaction
/// of two factors — each kept only when it adds rank to the design matrix of `rows`
/// (in that order), the others returned with why.
fn estimable_terms(
    factors: &[Factor],
    x: &[Vec<f64>],
    rows: &[usize],
) -> (Vec<Term>, Vec<(Term, DropReason)>) {
    let k = factors.len();
    let mut candidates = vec![Term::Intercept];
    candidates.extend((0..k).map(Term::Linear));
    candidates.extend((0..k).map(Term::Square));
    for i in 0..k {
        for j in i + 1..k {
            candidates.push(Term::Interaction(i, j));
        }
    }
    let mut kept: Vec<Term> = Vec::new();
    let mut dropped = Vec::new();
    let mut rank = 0;
    for t in candidates {
        if let Term::Square(i) = t {
            let mut distinct = factors[i].levels.clone();
            distinct.sort_by(f64::total_cmp);
            distinct.dedup();
            if distinct.len() < 3 {
                dropped.push((t, DropReason::TwoLevels));
                continue;
            }
        }
        kept.push(t);
        let a = DMatrix::from_fn(rows.len(), kept.len(), |r, c| kept[c].eval(&x[rows[r]]));
        let r = a.rank(1e-9 * a.norm().max(1.0));
        if r > rank {
            rank = r;
        } else {
            kept.pop();
            dropped.push((t, DropReason::Aliased));
        }
    }
    (kept, dropped)
}

/// Surfaces of every response column over coded runs.
#[must_use]
pub fn fit_all(factors: &[Factor], runs: &[Vec<f64>], y: &[Vec<f64>]) -> Vec<Surface> {
    let coded: Vec<Vec<f64>> = runs
        .iter()
        .map(|r| r.iter().zip(factors).map(|(v, f)| f.code(*v)).collect())
        .collect();
    let n = y.first().map_or(0, Vec::len);
    (0..n)
        .map(|k| fit_quadratic(factors, &coded, &y.iter().map(|r| r[k]).collect::<Vec<_>>()))
        .collect()
}
