//! The running peak of one limited quantity: the largest ratio seen so far and where.

use super::report::Peak;

/// Tracks the largest `(|value| − allowance) / limit` of one column or derived quantity; holds
/// nothing when the quantity has no (valid) limit.
#[derive(Debug, Clone)]
pub(super) struct PeakTracker {
    peak: Option<Peak>,
    started: bool,
}

/// A limit that is finite and positive, or none.
pub(super) fn valid_limit(l: Option<f64>) -> Option<f64> {
    l.filter(|l| l.is_finite() && *l > 0.0)
}

impl PeakTracker {
    /// A tracker of `column` against `limit` (ignored unless finite and positive).
    pub(super) fn new(column: String, limit: Option<f64>) -> PeakTracker {
        PeakTracker {
            peak: valid_limit(limit).map(|limit| Peak {
                column,
                index: 0,
                time: 0.0,
                value: 0.0,
                limit,
                ratio: 0.0,
            }),
            started: false,
        }
    }

    /// Offer `value` at sample `index`, time `time`; `allowance` is subtracted from its
    /// magnitude before dividing by the limit. The first offer fixes where a peak of ratio 0
    /// is reported; a later one replaces the peak only with a strictly larger ratio.
    pub(super) fn offer(&mut self, index: usize, time: f64, value: f64, allowance: f64) {
        let Some(p) = &mut self.peak else { return };
        if !self.started {
            self.started = true;
            p.index = index;
            p.time = time;
        }
        let ratio = (value.abs() - allowance).max(0.0) / p.limit;
        if ratio > p.ratio {
            p.index = index;
            p.time = time;
            p.value = value;
            p.ratio = ratio;
        }
    }

    /// Whether the quantity has a (valid) limit.
    pub(super) fn is_limited(&self) -> bool {
        self.peak.is_some()
    }

    /// The peak, if the quantity is limited.
    pub(super) fn finish(self) -> Option<Peak> {
        self.peak
    }
}
