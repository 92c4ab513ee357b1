//! The runs of an odometry calibration (`calibration`, `heading-calibration`): ratios of a
//! true to a measured length or turn, near 1, binned with their weights, and the weighted
//! median that is the calibration's estimate.

/// Weighted ratios within 1 ± `max_correction`, in bins of `bin`.
#[derive(Debug, Clone)]
pub struct RatioHistogram {
    max_correction: f64,
    bin: f64,
    weights: Vec<f64>,
    sum: f64,
    square_sum: f64,
}

impl RatioHistogram {
    pub fn new(max_correction: f64, bin: f64) -> RatioHistogram {
        RatioHistogram {
            max_correction,
            bin,
            weights: vec![0.0; (2.0 * max_correction / bin).round() as usize + 1],
            sum: 0.0,
            square_sum: 0.0,
        }
    }

    /// Adds `ratio` with `weight`; false (and nothing added) when it lies beyond
    /// 1 ± `max_correction`.
    pub fn add(&mut self, ratio: f64, weight: f64) -> bool {
        if ratio.is_nan() || (ratio - 1.0).abs() > self.max_correction {
            return false;
        }
        let bin = ((ratio - (1.0 - self.max_correction)) / self.bin).round() as usize;
        let Some(w) = self.weights.get_mut(bin) else {
            return false;
        };
        *w += weight;
        self.sum += weight;
        self.square_sum += weight * weight;
        true
    }

    /// The weights added.
    pub fn weight_sum(&self) -> f64 {
        self.sum
    }

    /// How many equal runs would weigh as these do (Σw)² / Σw².
    pub fn effective_count(&self) -> f64 {
        if self.square_sum > 0.0 {
            self.sum * self.sum / self.square_sum
        } else {
            0.0
        }
    }

    /// The weighted median (1 while empty).
    pub fn median(&self) -> f64 {
        if self.sum <= 0.0 {
            return 1.0;
        }
        let half = self.sum / 2.0;
        let mut below = 0.0;
        for (bin, w) in self.weights.iter().enumerate() {
            below += w;
            if below >= half {
                return self.ratio(bin);
            }
        }
        1.0
    }

    /// The weighted median of the distances from `centre` (0 while empty).
    pub fn median_deviation(&self, centre: f64) -> f64 {
        let mut deviations: Vec<(f64, f64)> = self
            .weights
            .iter()
            .enumerate()
            .filter(|(_, w)| **w > 0.0)
            .map(|(bin, w)| ((self.ratio(bin) - centre).abs(), *w))
            .collect();
        deviations.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut below = 0.0;
        deviations
            .iter()
            .find(|(_, w)| {
                below += w;
                below >= self.sum / 2.0
            })
            .map_or(0.0, |(d, _)| *d)
    }

    fn ratio(&self, bin: usize) -> f64 {
        1.0 - self.max_correction + bin as f64 * self.bin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_and_its_deviation_follow_the_weights() {
        let mut h = RatioHistogram::new(0.05, 0.001);
        assert_eq!(h.median(), 1.0);
        assert!(h.add(0.97, 1.0));
        assert!(h.add(1.02, 3.0));
        assert!(!h.add(1.2, 100.0), "beyond the correction");
        assert!((h.median() - 1.02).abs() < 1e-9);
        assert!((h.median_deviation(1.0) - 0.02).abs() < 1e-9);
        assert!((h.effective_count() - 1.6).abs() < 1e-9);
        assert_eq!(h.weight_sum(), 4.0);
    }
}
