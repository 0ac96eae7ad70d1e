//! Step-size control of the adaptive methods: the elementary controller
//! h·(1/err)^(1/k) combined with Gustafsson's predictive controller, which
//! follows a trend in the error from one accepted step to the next.
//!
//! Why the predictive part: in the circularisation burn the null-radial law's
//! time-to-go shrinks, so the local error at a fixed step grows by about 2×
//! per step. The elementary controller, which only sees the last error, then
//! proposes about the same step again (and after a rejection may not enlarge
//! it), and every other step was rejected: nine in a row in the Z-MAP burn.
//! The predictive factor (h_n/h_{n−1})·(err_{n−1}/err_n²)^(1/k) sees the
//! growth and shortens the step before it fails (Gustafsson 1994; Hairer &
//! Wanner, *Solving ODEs II*, §IV.8, as in their RADAU5); the smaller of the
//! two proposals is taken, so where the error does not trend the elementary
//! controller is unchanged.

/// The controller's state between steps.
#[derive(Debug, Clone, Copy)]
pub(super) struct Controller {
    /// 1/k, k = order of the error estimate + 1.
    exponent: f64,
    /// Safety factor.
    safety: f64,
    /// Bounds of the factor after an accepted step.
    min_factor: f64,
    max_factor: f64,
    /// The previous accepted step (0: none yet) and its error to the power
    /// 1/k (kept as the power: one `powf` per step instead of two).
    h_accepted: f64,
    err_accepted_pow: f64,
    /// Whether the last attempt was rejected.
    rejected_last: bool,
}

impl Controller {
    /// A controller for an error estimate of order `k − 1`, with the factor
    /// after an accepted step bounded to [`min_factor`, `max_factor`].
    pub(super) fn new(k: f64, min_factor: f64, max_factor: f64) -> Controller {
        Controller {
            exponent: 1.0 / k,
            safety: 0.9,
            min_factor,
            max_factor,
            h_accepted: 0.0,
            err_accepted_pow: 0.0,
            rejected_last: false,
        }
    }

    /// The step after accepting one of length `h` with scaled error `err` (≤ 1).
    pub(super) fn accepted(&mut self, h: f64, err: f64) -> f64 {
        let err = err.max(1e-10);
        // q = err^(−1/k); the predictive factor's (err_{n−1}/err_n²)^(1/k)
        // is err_{n−1}^(1/k)·q².
        let q = (-self.exponent * err.ln()).exp();
        let mut fac = self.safety * q;
        if self.h_accepted > 0.0 {
            // Gustafsson: the error's trend, err_{n−1}/err_n, predicts the next.
            let predicted = self.safety * (h / self.h_accepted) * (self.err_accepted_pow * q * q);
            fac = fac.min(predicted);
        }
        fac = fac.clamp(self.min_factor, self.max_factor);
        if self.rejected_last {
            fac = fac.min(1.0);
        }
        self.h_accepted = h;
        // As RADAU5: a tiny error says nothing about the trend.
        self.err_accepted_pow = if err >= 1e-2 { 1.0 / q } else { 1e-2f64.powf(self.exponent) };
        self.rejected_last = false;
        h * fac
    }

    /// The step after rejecting one of length `h` with scaled error `err` (> 1).
    pub(super) fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.rejected_last = true;
        h * (self.safety * err.powf(-self.exponent)).clamp(0.1, 1.0)
    }

    /// The step after a non-finite trial: a tenth.
    pub(super) fn failed(&mut self, h: f64) -> f64 {
        self.rejected_last = true;
        0.1 * h
    }

    /// A step redone to end at an event: the trend is broken.
    pub(super) fn redone(&mut self) {
        self.h_accepted = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_error_keeps_the_elementary_step() {
        let mut c = Controller::new(5.0, 0.2, 5.0);
        let h1 = c.accepted(1.0, 0.5);
        assert!((h1 - 0.9 * 0.5f64.powf(-0.2)).abs() < 1e-15);
        // Same error again at the new step: no trend, the elementary factor.
        let h2 = c.accepted(h1, 0.5);
        assert!((h2 / h1 - (0.9 * 0.5f64.powf(-0.2)).min(0.9 * (h1 / 1.0) * (0.5f64 / 0.25).powf(0.2))).abs() < 1e-12);
    }

    #[test]
    fn a_growing_error_shortens_the_step_before_it_fails() {
        let mut c = Controller::new(5.0, 0.2, 5.0);
        let _ = c.accepted(10.0, 0.3);
        // The error doubled at the same step: the next is shorter than the
        // elementary controller's.
        let h1 = 10.0;
        let h2 = c.accepted(h1, 0.6);
        let elementary = h1 * 0.9 * 0.6f64.powf(-0.2);
        assert!(h2 < 0.95 * elementary, "{h2} vs {elementary}");
        // After a rejection the accepted step does not grow.
        let h3 = c.rejected(h2, 1.5);
        assert!(h3 < h2);
        assert!(c.accepted(h3, 1e-6) <= h3);
        assert!(c.failed(1.0) == 0.1);
    }
}
