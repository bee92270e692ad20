//! Pooling an error map to one number: FLIP's weighted percentiles.

/// An error map's values, sorted, and their `f32` sum in row-major order: what the reference's
/// `pooling<float>` keeps for `getPercentile(p, weighted = true)`.
#[derive(Clone, Debug)]
pub(crate) struct WeightedPercentiles {
    sorted: Vec<f32>,
    sum: f32,
}

impl WeightedPercentiles {
    pub(crate) fn new(map: &[f32]) -> Self {
        let mut sorted = map.to_vec();
        sorted.sort_unstable_by(f32::total_cmp);
        Self {
            sum: map.iter().fold(0.0, |s, &v| s + v),
            sorted,
        }
    }

    /// The weighted percentile `p` (0..=1): the smallest error `e` such that the errors up to and
    /// including `e` (smallest first, summed in `f32`) exceed the fraction `p` of the total, so
    /// that large errors weigh more than small ones. `p` is first clamped to `0..=1 - 1/count`
    /// (as the `nv-flip` bindings do); 0 for an empty map, or when the running sum never
    /// exceeds it.
    pub(crate) fn get(&self, p: f32) -> f32 {
        let count = self.sorted.len();
        if count == 0 {
            return 0.0;
        }
        let p = p.clamp(0.0, 1.0 - (count as f32).recip());
        let mut running = 0.0f32;
        for &e in &self.sorted {
            running += e;
            if running > p * self.sum {
                return e;
            }
        }
        0.0
    }
}
