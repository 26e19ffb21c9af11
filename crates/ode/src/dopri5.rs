//! Dormand–Prince 5(4) integrator ([`Dopri5`]).

use crate::Integrator;
use crate::driver::EmbeddedPair;
use crate::{OdeSystem, Rcont, Stats, Tolerances, all_finite};

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; Hairer's DOPRI5).
// ---------------------------------------------------------------------------------------------

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= last row of A, FSAL).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;

// Error weights: 5th-order minus 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// Dense output (Hairer's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Adaptive Dormand–Prince 5(4) integrator with dense output and event location: the
/// [`Integrator`] with the DOPRI5 stepper (its calls are documented there).
///
/// All workspace arrays are stored inline; the struct can be reused for many calls of
/// [`solve`](Integrator::solve) without any allocation.
pub type Dopri5<const N: usize> = Integrator<Stepper<N>, N>;

/// The DOPRI5 stages, state and dense-output coefficients (the [`EmbeddedPair`] of the driver).
#[derive(Clone, Debug)]
pub struct Stepper<const N: usize> {
    /// Stages k1..k7 (k\[0\] is f at the step start, k\[6\] f at the step end).
    k: [[f64; N]; 7],
    y: [f64; N],
    y_new: [f64; N],
    y_stage: [f64; N],
    err: [f64; N],
    rcont: [[f64; N]; 5],
}

impl<const N: usize> Stepper<N> {
    /// Compute stages k2..k7 from `self.y` and `self.k[0]`; fills `y_new` and `err`.
    fn stages<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, h: f64, t_new: f64) {
        let y = &self.y;
        let ys = &mut self.y_stage;
        let k = &mut self.k;

        for i in 0..N {
            ys[i] = y[i] + h * A21 * k[0][i];
        }
        sys.rhs(t + C2 * h, ys, &mut k[1]);
        for i in 0..N {
            ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
        }
        sys.rhs(t + C3 * h, ys, &mut k[2]);
        for i in 0..N {
            ys[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
        }
        sys.rhs(t + C4 * h, ys, &mut k[3]);
        for i in 0..N {
            ys[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
        }
        sys.rhs(t + C5 * h, ys, &mut k[4]);
        for i in 0..N {
            ys[i] = y[i]
                + h * (A61 * k[0][i]
                    + A62 * k[1][i]
                    + A63 * k[2][i]
                    + A64 * k[3][i]
                    + A65 * k[4][i]);
        }
        sys.rhs(t + h, ys, &mut k[5]);
        for i in 0..N {
            self.y_new[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        sys.rhs(t_new, &self.y_new, &mut k[6]);
        for i in 0..N {
            self.err[i] = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
        }
    }

    /// Weighted RMS norm of `err` (NaN propagates).
    fn error_norm(&self, tol: Tolerances) -> f64 {
        if N == 0 {
            return 0.0;
        }
        let Tolerances { rtol, atol } = tol;
        let mut sum = 0.0;
        for i in 0..N {
            let sk =
                atol + rtol * crate::math::fabs(self.y[i]).max(crate::math::fabs(self.y_new[i]));
            let r = self.err[i] / sk;
            sum += r * r;
        }
        crate::math::sqrt(sum / N as f64)
    }

    /// Coefficients of the continuous extension over the accepted step of size `h`.
    fn dense_coefficients(&mut self, h: f64) {
        let k = &self.k;
        for i in 0..N {
            let ydiff = self.y_new[i] - self.y[i];
            let bspl = h * k[0][i] - ydiff;
            self.rcont[0][i] = self.y[i];
            self.rcont[1][i] = ydiff;
            self.rcont[2][i] = bspl;
            self.rcont[3][i] = ydiff - h * k[6][i] - bspl;
            self.rcont[4][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
    }
}

impl<const N: usize> EmbeddedPair<N> for Stepper<N> {
    fn fresh() -> Self {
        Self {
            k: [[0.0; N]; 7],
            y: [0.0; N],
            y_new: [0.0; N],
            y_stage: [0.0; N],
            err: [0.0; N],
            rcont: [[0.0; N]; 5],
        }
    }

    // Step-size controller (Hairer's DOPRI5 defaults).
    const SAFETY: f64 = 0.9;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 10.0;
    const BETA: f64 = 0.04;
    const EXPO1: f64 = 0.2 - Self::BETA * 0.75;
    const HINIT_EXPONENT: f64 = 0.2;
    const STEP_EVALS: u64 = 6;
    const ACCEPT_BEFORE_EVENTS: bool = true;

    fn start<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, y0: &[f64; N]) -> bool {
        self.y = *y0;
        sys.rhs(t, &self.y, &mut self.k[0]);
        all_finite(&self.k[0])
    }

    fn hinit_parts(&mut self) -> (&[f64; N], &[f64; N], &mut [f64; N], &mut [f64; N]) {
        let [k1, k2, ..] = &mut self.k;
        (&self.y, k1, &mut self.y_stage, k2)
    }

    fn step<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
        tol: Tolerances,
    ) -> (f64, bool) {
        self.stages(sys, t, h, t_new);
        let err = self.error_norm(tol);
        let finite = err.is_finite() && all_finite(&self.y_new) && all_finite(&self.k[6]);
        (err, finite)
    }

    fn complete<S: OdeSystem<N>>(&mut self, _: &mut S, _: f64, _: &mut Stats) -> bool {
        true
    }

    fn dense_stages<S: OdeSystem<N>>(
        &mut self,
        _: &mut S,
        _: f64,
        _: f64,
        _: bool,
        _: &mut Stats,
    ) -> bool {
        true
    }

    fn dense_coefficients(&mut self, h: f64) {
        Stepper::dense_coefficients(self, h);
    }

    fn rcont(&self) -> Rcont<'_, N> {
        Rcont::Dopri5(&self.rcont)
    }

    fn y(&self) -> &[f64; N] {
        &self.y
    }

    fn y_new(&self) -> &[f64; N] {
        &self.y_new
    }

    fn advance(&mut self) {
        self.y = self.y_new;
        self.k[0] = self.k[6];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DenseStep, Dopri5Options};

    #[test]
    fn butcher_tableau_is_consistent() {
        let rows: [(f64, &[f64]); 6] = [
            (C2, &[A21]),
            (C3, &[A31, A32]),
            (C4, &[A41, A42, A43]),
            (C5, &[A51, A52, A53, A54]),
            (1.0, &[A61, A62, A63, A64, A65]),
            (1.0, &[A71, 0.0, A73, A74, A75, A76]),
        ];
        for (c, a) in rows {
            let s: f64 = a.iter().sum();
            assert!((s - c).abs() < 1e-14, "row sum {s} != c {c}");
        }
        let e_sum = E1 + E3 + E4 + E5 + E6 + E7;
        assert!(e_sum.abs() < 1e-15, "error weights sum {e_sum}");
        // 5th-order weights integrate t^4 exactly: sum b_i c_i^4 = 1/5.
        let b = [A71, 0.0, A73, A74, A75, A76, 0.0];
        let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
        let m4: f64 = b.iter().zip(c).map(|(b, c)| b * c.powi(4)).sum();
        assert!((m4 - 0.2).abs() < 1e-14, "sum b c^4 = {m4}");
    }

    /// y' = 5 t^4: DOPRI5 (order 5) integrates it exactly in one step.
    struct Quartic;
    impl OdeSystem<1> for Quartic {
        fn rhs(&mut self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
            dydt[0] = 5.0 * t.powi(4);
        }
    }

    #[test]
    fn fixed_step_is_exact_for_quartic_rhs() {
        let mut s = Dopri5::<1>::new(Dopri5Options::default());
        let mut y = [0.0];
        let err = s.step_fixed(&mut Quartic, 0.0, &mut y, 1.0);
        assert!((y[0] - 1.0).abs() < 1e-14, "y = {}", y[0]);
        assert!(err.is_finite());
    }

    /// y' = 4 t^3 (y = t^4): the 4th-order continuous extension reproduces it exactly.
    struct Cubic;
    impl OdeSystem<1> for Cubic {
        fn rhs(&mut self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
            dydt[0] = 4.0 * t.powi(3);
        }
    }

    #[test]
    fn dense_output_matches_step_endpoints() {
        let mut s = Dopri5::<1>::new(Dopri5Options::default());
        let mut y = [0.0];
        s.step_fixed(&mut Cubic, 0.0, &mut y, 0.5);
        let s = &mut s.stepper;
        s.dense_coefficients(0.5);
        let d = DenseStep {
            t_old: 0.0,
            h: 0.5,
            t_end: 0.5,
            rcont: Rcont::Dopri5(&s.rcont),
            y_end: &s.y_new,
        };
        let mut out = [0.0];
        d.eval(0.0, &mut out);
        assert_eq!(out[0], 0.0);
        d.eval(0.5, &mut out);
        assert!((out[0] - s.y_new[0]).abs() < 1e-16);
        for j in 1..10 {
            let t = 0.05 * f64::from(j);
            d.eval(t, &mut out);
            assert!(
                (out[0] - t.powi(4)).abs() < 1e-15,
                "dense({t}) = {}",
                out[0]
            );
        }
    }
}
