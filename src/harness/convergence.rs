//! Convergence with the spacing: the observed order of an error and its
//! Richardson extrapolation to dx -> 0.

/// Least-squares slope of ln e against ln dx: the observed order.
pub fn observed_order(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(h, e)| *h > 0.0 && *e > 0.0)
        .map(|(h, e)| (h.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// A Richardson extrapolation from three spacings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Richardson {
    /// The order p of e(dx) = e0 + C dx^p through the three points.
    pub order: f64,
    /// e0, the value extrapolated to dx -> 0.
    pub converged: f64,
}

/// Fits e(dx) = e0 + C dx^p exactly through three (dx, e) points of
/// distinct spacings (any ratios). None when the three are not monotone in
/// dx, or need p outside [0.05, 8]: not in the asymptotic range.
pub fn richardson(points: &[(f64, f64); 3]) -> Option<Richardson> {
    let mut p = *points;
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let [(h1, e1), (h2, e2), (h3, e3)] = p;
    if !(h1 > 0.0 && h1 < h2 && h2 < h3) || e3 == e2 {
        return None;
    }
    let r = (e2 - e1) / (e3 - e2);
    // f(q) = (h2^q - h1^q) / (h3^q - h2^q) falls from ln(h2/h1)/ln(h3/h2)
    // (q -> 0) towards 0 as q grows.
    let f = |q: f64| (h2.powf(q) - h1.powf(q)) / (h3.powf(q) - h2.powf(q));
    let (mut lo, mut hi) = (0.05, 8.0);
    if !(r <= f(lo) && r >= f(hi)) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let order = 0.5 * (lo + hi);
    let c = (e2 - e1) / (h2.powf(order) - h1.powf(order));
    Some(Richardson {
        order,
        converged: e1 - c * h1.powf(order),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observed_order_of_a_power_law_is_its_exponent() {
        let pts: Vec<(f64, f64)> = [0.02, 0.014, 0.01, 0.005]
            .iter()
            .map(|&h: &f64| (h, 3.0 * h.powf(1.7)))
            .collect();
        assert!((observed_order(&pts).unwrap() - 1.7).abs() < 1e-12);
        assert_eq!(observed_order(&pts[..1]), None);
    }

    #[test]
    fn richardson_recovers_the_limit_and_order_at_uneven_ratios() {
        for (e0, c, p) in [(0.01, 2.0, 1.0), (0.004, -0.5, 2.3), (0.0, 1.0, 0.5)] {
            let e = |h: f64| e0 + c * h.powf(p);
            let pts = [(0.005, e(0.005)), (0.0071, e(0.0071)), (0.0137, e(0.0137))];
            let r = richardson(&pts).unwrap();
            assert!((r.order - p).abs() < 1e-9, "{r:?} vs p = {p}");
            assert!(
                (r.converged - e0).abs() < 1e-9 * c.abs(),
                "{r:?} vs e0 = {e0}"
            );
        }
        // Not monotone in dx: no estimate.
        assert_eq!(richardson(&[(0.005, 1.0), (0.01, 0.5), (0.02, 2.0)]), None);
        // Equal spacings: no estimate.
        assert_eq!(richardson(&[(0.01, 1.0), (0.01, 0.5), (0.02, 2.0)]), None);
    }
}
