//! Rank statistics and histograms (Monte Carlo drivers and plots).

/// Ranks with ties averaged (1-based).
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let rank = 0.5 * (i + j) as f64 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = rank;
        }
        i = j + 1;
    }
    r
}

/// Spearman rank correlation (0 when either side is constant).
#[must_use]
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    if n < 2.0 {
        return 0.0;
    }
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx <= 0.0 || syy <= 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// `count` equal bins spanning some values, one bin of width 1 when they are all equal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bins {
    lo: f64,
    width: f64,
    count: usize,
}

impl Bins {
    /// The bins spanning the finite `values`; `None` when there is none.
    #[must_use]
    pub fn spanning(values: &[f64], count: usize) -> Option<Self> {
        let count = count.max(1);
        let finite = values.iter().copied().filter(|v| v.is_finite());
        let lo = finite.clone().fold(f64::INFINITY, f64::min);
        let hi = finite.fold(f64::NEG_INFINITY, f64::max);
        lo.is_finite().then(|| Self {
            lo,
            width: if hi > lo {
                (hi - lo) / count as f64
            } else {
                1.0
            },
            count,
        })
    }

    /// The bin of `v` (values beyond the span go to the end bins).
    #[must_use]
    pub fn index(&self, v: f64) -> usize {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let k = ((v - self.lo) / self.width).floor().max(0.0) as usize;
        k.min(self.count - 1)
    }

    /// The bin centres.
    #[must_use]
    pub fn centres(&self) -> Vec<f64> {
        (0..self.count)
            .map(|k| self.lo + self.width * (k as f64 + 0.5))
            .collect()
    }
}

/// Histogram of `values` in `bins` equal bins: (bin centres, counts).
#[must_use]
pub fn histogram(values: &[f64], bins: usize) -> (Vec<f64>, Vec<usize>) {
    let Some(b) = Bins::spanning(values, bins) else {
        return (Vec::new(), Vec::new());
    };
    let mut counts = vec![0usize; b.count];
    for v in values.iter().filter(|v| v.is_finite()) {
        counts[b.index(*v)] += 1;
    }
    (b.centres(), counts)
}

/// The one-sided 95 % lower confidence bound of a proportion (Wilson score interval,
/// z = 1.6449): `successes` of `n` trials, as a fraction in 0…1 (0 when n = 0).
#[must_use]
pub fn wilson_lower_95(successes: usize, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    wilson_lower_95_of(successes as f64 / n as f64, n as f64)
}

/// [`wilson_lower_95`] of an estimated proportion `p` (0…1) on `n` trials, `n` real: the
/// effective sample size of a weighted (importance-sampled) estimate.
#[must_use]
pub fn wilson_lower_95_of(p: f64, n: f64) -> f64 {
    /// The standard normal's 95th percentile.
    const Z: f64 = 1.644_853_626_951_472_2;
    if n <= 0.0 {
        return 0.0;
    }
    let z2 = Z * Z;
    let centre = p + z2 / (2.0 * n);
    let spread = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - spread) / (1.0 + z2 / n)).max(0.0)
}

/// The half-width of the two-sided 95 % Wilson score interval (z = 1.9600) of a proportion
/// `p` (0…1) on `n` trials, as a fraction: `z/(1 + z²/n)·√(p(1 − p)/n + z²/(4n²))`
/// (1 when n = 0).
#[must_use]
pub fn wilson_half_width_95(p: f64, n: f64) -> f64 {
    /// The standard normal's 97.5th percentile.
    const Z: f64 = 1.959_963_984_540_054;
    if n <= 0.0 {
        return 1.0;
    }
    let z2 = Z * Z;
    Z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt()
}

/// The fewest trials whose two-sided 95 % Wilson half-width at proportion `p` (0…1) is at
/// most `half_width` (a fraction, > 0): the half-width falls with n, so a doubling then a
/// bisection on the integers. `p` outside 0…1 is clamped.
#[must_use]
pub fn wilson_samples_for_half_width_95(p: f64, half_width: f64) -> usize {
    let p = if p.is_finite() {
        p.clamp(0.0, 1.0)
    } else {
        0.5
    };
    if half_width.is_nan() || half_width <= 0.0 {
        return usize::MAX;
    }
    let fits = |n: usize| wilson_half_width_95(p, n as f64) <= half_width;
    let mut hi = 1usize;
    while !fits(hi) {
        hi = hi.saturating_mul(2);
        if hi == usize::MAX {
            return hi;
        }
    }
    let mut lo = hi / 2; // does not fit (or 0)
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if fits(mid) { hi = mid } else { lo = mid }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_of_monotone_and_ties() {
        assert!((spearman(&[1.0, 2.0, 3.0, 4.0], &[10.0, 20.0, 30.0, 45.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[1.0, 1.0, 1.0]), 0.0);
        assert_eq!(ranks(&[5.0, 1.0, 5.0]), vec![2.5, 1.0, 2.5]);
    }

    /// The Wilson bound by hand (z = Φ⁻¹(0.95)): 95 of 100 → 0.900839; all of n → n/(n+z²).
    #[test]
    fn wilson_lower_bound_of_known_proportions() {
        assert!((wilson_lower_95(95, 100) - 0.900_838_914_7).abs() < 1e-9);
        let z2 = 1.644_853_626_951_472_2_f64.powi(2);
        assert!((wilson_lower_95(2000, 2000) - 2000.0 / (2000.0 + z2)).abs() < 1e-12);
        assert_eq!(wilson_lower_95(0, 50), 0.0);
        assert_eq!(wilson_lower_95(0, 0), 0.0);
    }

    #[test]
    fn histogram_counts_every_value() {
        let (c, n) = histogram(&[0.0, 0.1, 0.5, 0.9, 1.0], 2);
        assert_eq!(n, vec![2, 3]);
        assert!((c[0] - 0.25).abs() < 1e-12);
    }

    /// The half-width by hand at p = ½, n = 100: z/(1 + z²/100)·√(1/400 + z²/40000)
    /// = 0.096 2; the n for 1 point at p = 0.9 is near the normal approximation's
    /// z²·p(1 − p)/0.01² = 3457.3, and is the first n whose half-width fits.
    #[test]
    fn wilson_half_width_and_the_samples_it_takes() {
        let z = 1.959_963_984_540_054_f64;
        let by_hand = z / (1.0 + z * z / 100.0) * (0.25 / 100.0 + z * z / 40_000.0).sqrt();
        assert!((wilson_half_width_95(0.5, 100.0) - by_hand).abs() < 1e-15);
        assert!((by_hand - 0.0962).abs() < 1e-4, "{by_hand}");
        let n = wilson_samples_for_half_width_95(0.9, 0.01);
        assert!(wilson_half_width_95(0.9, n as f64) <= 0.01);
        assert!(wilson_half_width_95(0.9, (n - 1) as f64) > 0.01);
        let normal = z * z * 0.09 / 1e-4;
        assert!((n as f64 - normal).abs() < 10.0, "{n} against {normal}");
        // p = ½ takes the most; p = 1 the fewest (z²/(4·h²)·… small).
        assert!(wilson_samples_for_half_width_95(0.5, 0.01) > n);
        assert!(wilson_samples_for_half_width_95(1.0, 0.01) < 200);
        assert_eq!(wilson_samples_for_half_width_95(0.5, 0.0), usize::MAX);
    }
}
