//! Straight lines through tabulated data: linear interpolation and the least-squares
//! line (free intercept) with its largest residual, for the base study's linearity.

/// `y(at)` by linear interpolation of `(x, y)`, `x` increasing; `None` outside
/// `[x_first, x_last]` or when the table is empty.
#[must_use]
pub fn interpolate(x: &[f64], y: &[f64], at: f64) -> Option<f64> {
    let (first, last) = (*x.first()?, *x.last()?);
    if !(first..=last).contains(&at) || x.len() != y.len() {
        return None;
    }
    let k = x.partition_point(|&xi| xi < at);
    if k == 0 {
        return Some(y[0]);
    }
    let (x0, x1) = (x[k - 1], x[k]);
    let (y0, y1) = (y[k - 1], y[k]);
    let t = if x1 > x0 { (at - x0) / (x1 - x0) } else { 0.0 };
    Some(y0 + t * (y1 - y0))
}

/// The largest |y − (c0 + c1·x)| over the points, where `c0 + c1·x` is the least-squares
/// line of `(x, y)` with a free intercept; `None` with fewer than two distinct `x`.
#[must_use]
pub fn largest_residual_from_line(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    if n < 2 {
        return None;
    }
    let mean_x = x[..n].iter().sum::<f64>() / n as f64;
    let mean_y = y[..n].iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (xi, yi) in x[..n].iter().zip(&y[..n]) {
        sxy += (xi - mean_x) * (yi - mean_y);
        sxx += (xi - mean_x) * (xi - mean_x);
    }
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = mean_y - slope * mean_x;
    Some(
        x[..n]
            .iter()
            .zip(&y[..n])
            .map(|(xi, yi)| (yi - (intercept + slope * xi)).abs())
            .fold(0.0, f64::max),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_on_a_line_and_none_outside() {
        let x = [0.0, 1.0, 3.0];
        let y = [1.0, 3.0, 7.0];
        assert_eq!(interpolate(&x, &y, 2.0), Some(5.0));
        assert_eq!(interpolate(&x, &y, 0.0), Some(1.0));
        assert_eq!(interpolate(&x, &y, 3.0), Some(7.0));
        assert_eq!(interpolate(&x, &y, 3.1), None);
        assert_eq!(interpolate(&[], &[], 0.0), None);
    }

    #[test]
    fn a_line_has_no_residual_and_a_parabola_the_hand_one() {
        let x: Vec<f64> = (0..11).map(f64::from).collect();
        let line: Vec<f64> = x.iter().map(|v| 2.5 - 0.75 * v).collect();
        assert!(largest_residual_from_line(&x, &line).unwrap() < 1e-12);
        // y = x² at 0, ½, 1: the line is x − 1/12, the residuals 1/12, −1/6, 1/12.
        let r = largest_residual_from_line(&[0.0, 0.5, 1.0], &[0.0, 0.25, 1.0]).unwrap();
        assert!((r - 1.0 / 6.0).abs() < 1e-15, "{r}");
        assert_eq!(largest_residual_from_line(&[1.0, 1.0], &[0.0, 2.0]), None);
        assert_eq!(largest_residual_from_line(&[1.0], &[0.0]), None);
    }
}
