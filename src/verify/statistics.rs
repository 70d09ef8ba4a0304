//! The statistics of a verdict: Wilson and Clopper-Pearson intervals, exact binomial tails, and
//! at noise 0 the lift bound a grasp's force is judged against.

use super::{GRAVITY, MARGINAL_SHARE, Verdict, Z95};
use crate::simulation::{EpisodeConfig, ObjectModel};

/// The 95 % Wilson score interval of `successes` in `n` trials ((0, 1) for none).
pub fn wilson_interval(successes: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The verdict of an interval of the success rate.
pub fn verdict_of(interval: (f64, f64)) -> Verdict {
    if interval.1 < 0.5 {
        Verdict::Refuted
    } else if interval.0 < 0.5 {
        Verdict::Weak
    } else {
        Verdict::Confirmed
    }
}

/// P(X ≤ s) for X ~ Binomial(n, p), summed in logarithms so large n does not underflow.
pub fn binomial_cdf(s: usize, n: usize, p: f64) -> f64 {
    if s >= n || p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return 0.0;
    }
    let (ln_p, ln_q) = (p.ln(), (1.0 - p).ln());
    let mut ln_pmf = n as f64 * ln_q;
    let mut total = ln_pmf.exp();
    for k in 0..s {
        ln_pmf += ((n - k) as f64 / (k + 1) as f64).ln() + ln_p - ln_q;
        total += ln_pmf.exp();
    }
    total.min(1.0)
}

/// One-sided exact p-values of `successes` in `n` against a rate of one half: (that the rate is
/// below, that it is above).
pub fn one_sided_p_values(successes: usize, n: usize) -> (f64, f64) {
    let below = binomial_cdf(successes, n, 0.5);
    let above = if successes == 0 {
        1.0
    } else {
        1.0 - binomial_cdf(successes - 1, n, 0.5)
    };
    (below, above)
}

/// Clopper-Pearson bounds of the rate, each one-sided at `level`: the rates at which
/// `successes` in `n` is as extreme as `level` (by bisection; 0 and 1 at the edges).
pub fn clopper_pearson(successes: usize, n: usize, level: f64) -> (f64, f64) {
    let solve = |too_high: &dyn Fn(f64) -> bool| {
        let (mut low, mut high) = (0.0f64, 1.0f64);
        for _ in 0..60 {
            let middle = (low + high) / 2.0;
            if too_high(middle) {
                high = middle;
            } else {
                low = middle;
            }
        }
        (low + high) / 2.0
    };
    let lower = if successes == 0 {
        0.0
    } else {
        // The smallest rate at which P(X ≥ s) exceeds the level.
        solve(&|p| 1.0 - binomial_cdf(successes - 1, n, p) > level)
    };
    let upper = if successes >= n {
        1.0
    } else {
        // The largest rate at which P(X ≤ s) exceeds the level.
        solve(&|p| binomial_cdf(successes, n, p) < level)
    };
    (lower, upper)
}

/// The verdict of `successes` in `n` noisy episodes, each one-sided test at `level`.
pub fn noisy_verdict(successes: usize, n: usize, level: f64) -> Verdict {
    let (below, above) = one_sided_p_values(successes, n);
    // The most extreme count, 0 or n in n, has p-value 0.5ⁿ: above the level, nothing decides.
    if 0.5f64.powi(n.min(i32::MAX as usize) as i32) > level {
        Verdict::Undecided
    } else if below <= level {
        Verdict::Refuted
    } else if above <= level {
        Verdict::Confirmed
    } else {
        Verdict::Weak
    }
}

/// Coulomb's least force per pad that lifts `object` with the lift's acceleration: two pads each
/// pressing F carry at most 2 µ F, against m (g + a).
pub fn lift_bound(object: &ObjectModel, config: &EpisodeConfig) -> f64 {
    object.mass_kg * (GRAVITY + config.lift_acceleration_m_s2) / (2.0 * object.friction)
}

/// The verdict of one nominal episode: its outcome, unless the force is within
/// [`MARGINAL_SHARE`] of the lift bound.
pub fn nominal_verdict(success: bool, force_share: f64) -> Verdict {
    if (force_share - 1.0).abs() <= MARGINAL_SHARE {
        Verdict::Marginal
    } else if success {
        Verdict::Confirmed
    } else {
        Verdict::Refuted
    }
}
