//! Dormand–Prince 8(5,3) integrator ([`Dop853`]) with the 7th-order dense output.
//!
//! Coefficients: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*
//! (2nd ed., §II.10), as published in Hairer's `dop853.f` (version of 2004). The literals
//! below were generated mechanically from SciPy's transcription of that file,
//! `scipy/integrate/_ivp/dop853_coefficients.py` (SciPy 1.17.1), keeping every published
//! digit; they were compared with the `PARAMETER` statements of `dop853.f` (via the MESA
//! port, `mod_dop853`), and the unit tests below check the row sums, the quadrature conditions
//! of orders 8, 5 and 3 and the exactness of the dense output on polynomials.
//!
//! Names follow `dop853.f`: `Ci_j` / `Ai_j` are `c_i` / `a_ij` of stage `i` (1-based),
//! `Bj` the 8th-order weights (= the FSAL stage 13), `ERj` the weights of the 8th- minus
//! 5th-order solution, `BHH1..3` the 3rd-order weights (stages 1, 9, 12), and `Di_j` the
//! coefficients of the dense-output polynomials 4..7 (`CONTD8`); stages 14..16 exist only for
//! the dense output.

use crate::Integrator;
use crate::driver::EmbeddedPair;
use crate::{OdeSystem, Rcont, Stats, Tolerances, all_finite};

// ---------------------------------------------------------------------------------------------
// DOP853 coefficients (see the module documentation for the source).
// ---------------------------------------------------------------------------------------------

// The literals keep every published digit (more than f64 holds) so that they can be compared
// with the source digit by digit.
#[allow(clippy::excessive_precision)]
mod coefficients {
    pub(super) const C2: f64 = 0.526001519587677318785587544488e-01;
    pub(super) const C3: f64 = 0.789002279381515978178381316732e-01;
    pub(super) const C4: f64 = 0.118350341907227396726757197510;
    pub(super) const C5: f64 = 0.281649658092772603273242802490;
    pub(super) const C6: f64 = 0.333333333333333333333333333333;
    pub(super) const C7: f64 = 0.25;
    pub(super) const C8: f64 = 0.307692307692307692307692307692;
    pub(super) const C9: f64 = 0.651282051282051282051282051282;
    pub(super) const C10: f64 = 0.6;
    pub(super) const C11: f64 = 0.857142857142857142857142857142;
    pub(super) const C14: f64 = 0.1;
    pub(super) const C15: f64 = 0.2;
    pub(super) const C16: f64 = 0.777777777777777777777777777778;

    pub(super) const A2_1: f64 = 5.26001519587677318785587544488e-2;
    pub(super) const A3_1: f64 = 1.97250569845378994544595329183e-2;
    pub(super) const A3_2: f64 = 5.91751709536136983633785987549e-2;
    pub(super) const A4_1: f64 = 2.95875854768068491816892993775e-2;
    pub(super) const A4_3: f64 = 8.87627564304205475450678981324e-2;
    pub(super) const A5_1: f64 = 2.41365134159266685502369798665e-1;
    pub(super) const A5_3: f64 = -8.84549479328286085344864962717e-1;
    pub(super) const A5_4: f64 = 9.24834003261792003115737966543e-1;
    pub(super) const A6_1: f64 = 3.7037037037037037037037037037e-2;
    pub(super) const A6_4: f64 = 1.70828608729473871279604482173e-1;
    pub(super) const A6_5: f64 = 1.25467687566822425016691814123e-1;
    pub(super) const A7_1: f64 = 3.7109375e-2;
    pub(super) const A7_4: f64 = 1.70252211019544039314978060272e-1;
    pub(super) const A7_5: f64 = 6.02165389804559606850219397283e-2;
    pub(super) const A7_6: f64 = -1.7578125e-2;
    pub(super) const A8_1: f64 = 3.70920001185047927108779319836e-2;
    pub(super) const A8_4: f64 = 1.70383925712239993810214054705e-1;
    pub(super) const A8_5: f64 = 1.07262030446373284651809199168e-1;
    pub(super) const A8_6: f64 = -1.53194377486244017527936158236e-2;
    pub(super) const A8_7: f64 = 8.27378916381402288758473766002e-3;
    pub(super) const A9_1: f64 = 6.24110958716075717114429577812e-1;
    pub(super) const A9_4: f64 = -3.36089262944694129406857109825;
    pub(super) const A9_5: f64 = -8.68219346841726006818189891453e-1;
    pub(super) const A9_6: f64 = 2.75920996994467083049415600797e1;
    pub(super) const A9_7: f64 = 2.01540675504778934086186788979e1;
    pub(super) const A9_8: f64 = -4.34898841810699588477366255144e1;
    pub(super) const A10_1: f64 = 4.77662536438264365890433908527e-1;
    pub(super) const A10_4: f64 = -2.48811461997166764192642586468;
    pub(super) const A10_5: f64 = -5.90290826836842996371446475743e-1;
    pub(super) const A10_6: f64 = 2.12300514481811942347288949897e1;
    pub(super) const A10_7: f64 = 1.52792336328824235832596922938e1;
    pub(super) const A10_8: f64 = -3.32882109689848629194453265587e1;
    pub(super) const A10_9: f64 = -2.03312017085086261358222928593e-2;
    pub(super) const A11_1: f64 = -9.3714243008598732571704021658e-1;
    pub(super) const A11_4: f64 = 5.18637242884406370830023853209;
    pub(super) const A11_5: f64 = 1.09143734899672957818500254654;
    pub(super) const A11_6: f64 = -8.14978701074692612513997267357;
    pub(super) const A11_7: f64 = -1.85200656599969598641566180701e1;
    pub(super) const A11_8: f64 = 2.27394870993505042818970056734e1;
    pub(super) const A11_9: f64 = 2.49360555267965238987089396762;
    pub(super) const A11_10: f64 = -3.0467644718982195003823669022;
    pub(super) const A12_1: f64 = 2.27331014751653820792359768449;
    pub(super) const A12_4: f64 = -1.05344954667372501984066689879e1;
    pub(super) const A12_5: f64 = -2.00087205822486249909675718444;
    pub(super) const A12_6: f64 = -1.79589318631187989172765950534e1;
    pub(super) const A12_7: f64 = 2.79488845294199600508499808837e1;
    pub(super) const A12_8: f64 = -2.85899827713502369474065508674;
    pub(super) const A12_9: f64 = -8.87285693353062954433549289258;
    pub(super) const A12_10: f64 = 1.23605671757943030647266201528e1;
    pub(super) const A12_11: f64 = 6.43392746015763530355970484046e-1;
    pub(super) const B1: f64 = 5.42937341165687622380535766363e-2;
    pub(super) const B6: f64 = 4.45031289275240888144113950566;
    pub(super) const B7: f64 = 1.89151789931450038304281599044;
    pub(super) const B8: f64 = -5.8012039600105847814672114227;
    pub(super) const B9: f64 = 3.1116436695781989440891606237e-1;
    pub(super) const B10: f64 = -1.52160949662516078556178806805e-1;
    pub(super) const B11: f64 = 2.01365400804030348374776537501e-1;
    pub(super) const B12: f64 = 4.47106157277725905176885569043e-2;
    pub(super) const A14_1: f64 = 5.61675022830479523392909219681e-2;
    pub(super) const A14_7: f64 = 2.53500210216624811088794765333e-1;
    pub(super) const A14_8: f64 = -2.46239037470802489917441475441e-1;
    pub(super) const A14_9: f64 = -1.24191423263816360469010140626e-1;
    pub(super) const A14_10: f64 = 1.5329179827876569731206322685e-1;
    pub(super) const A14_11: f64 = 8.20105229563468988491666602057e-3;
    pub(super) const A14_12: f64 = 7.56789766054569976138603589584e-3;
    pub(super) const A14_13: f64 = -8.298e-3;
    pub(super) const A15_1: f64 = 3.18346481635021405060768473261e-2;
    pub(super) const A15_6: f64 = 2.83009096723667755288322961402e-2;
    pub(super) const A15_7: f64 = 5.35419883074385676223797384372e-2;
    pub(super) const A15_8: f64 = -5.49237485713909884646569340306e-2;
    pub(super) const A15_11: f64 = -1.08347328697249322858509316994e-4;
    pub(super) const A15_12: f64 = 3.82571090835658412954920192323e-4;
    pub(super) const A15_13: f64 = -3.40465008687404560802977114492e-4;
    pub(super) const A15_14: f64 = 1.41312443674632500278074618366e-1;
    pub(super) const A16_1: f64 = -4.28896301583791923408573538692e-1;
    pub(super) const A16_6: f64 = -4.69762141536116384314449447206;
    pub(super) const A16_7: f64 = 7.68342119606259904184240953878;
    pub(super) const A16_8: f64 = 4.06898981839711007970213554331;
    pub(super) const A16_9: f64 = 3.56727187455281109270669543021e-1;
    pub(super) const A16_13: f64 = -1.39902416515901462129418009734e-3;
    pub(super) const A16_14: f64 = 2.9475147891527723389556272149;
    pub(super) const A16_15: f64 = -9.15095847217987001081870187138;

    pub(super) const BHH1: f64 = 0.244094488188976377952755905512;
    pub(super) const BHH2: f64 = 0.733846688281611857341361741547;
    pub(super) const BHH3: f64 = 0.220588235294117647058823529412e-1;

    pub(super) const ER1: f64 = 0.1312004499419488073250102996e-1;
    pub(super) const ER6: f64 = -0.1225156446376204440720569753e+1;
    pub(super) const ER7: f64 = -0.4957589496572501915214079952;
    pub(super) const ER8: f64 = 0.1664377182454986536961530415e+1;
    pub(super) const ER9: f64 = -0.3503288487499736816886487290;
    pub(super) const ER10: f64 = 0.3341791187130174790297318841;
    pub(super) const ER11: f64 = 0.8192320648511571246570742613e-1;
    pub(super) const ER12: f64 = -0.2235530786388629525884427845e-1;

    pub(super) const D4_1: f64 = -0.84289382761090128651353491142e+1;
    pub(super) const D4_6: f64 = 0.56671495351937776962531783590;
    pub(super) const D4_7: f64 = -0.30689499459498916912797304727e+1;
    pub(super) const D4_8: f64 = 0.23846676565120698287728149680e+1;
    pub(super) const D4_9: f64 = 0.21170345824450282767155149946e+1;
    pub(super) const D4_10: f64 = -0.87139158377797299206789907490;
    pub(super) const D4_11: f64 = 0.22404374302607882758541771650e+1;
    pub(super) const D4_12: f64 = 0.63157877876946881815570249290;
    pub(super) const D4_13: f64 = -0.88990336451333310820698117400e-1;
    pub(super) const D4_14: f64 = 0.18148505520854727256656404962e+2;
    pub(super) const D4_15: f64 = -0.91946323924783554000451984436e+1;
    pub(super) const D4_16: f64 = -0.44360363875948939664310572000e+1;
    pub(super) const D5_1: f64 = 0.10427508642579134603413151009e+2;
    pub(super) const D5_6: f64 = 0.24228349177525818288430175319e+3;
    pub(super) const D5_7: f64 = 0.16520045171727028198505394887e+3;
    pub(super) const D5_8: f64 = -0.37454675472269020279518312152e+3;
    pub(super) const D5_9: f64 = -0.22113666853125306036270938578e+2;
    pub(super) const D5_10: f64 = 0.77334326684722638389603898808e+1;
    pub(super) const D5_11: f64 = -0.30674084731089398182061213626e+2;
    pub(super) const D5_12: f64 = -0.93321305264302278729567221706e+1;
    pub(super) const D5_13: f64 = 0.15697238121770843886131091075e+2;
    pub(super) const D5_14: f64 = -0.31139403219565177677282850411e+2;
    pub(super) const D5_15: f64 = -0.93529243588444783865713862664e+1;
    pub(super) const D5_16: f64 = 0.35816841486394083752465898540e+2;
    pub(super) const D6_1: f64 = 0.19985053242002433820987653617e+2;
    pub(super) const D6_6: f64 = -0.38703730874935176555105901742e+3;
    pub(super) const D6_7: f64 = -0.18917813819516756882830838328e+3;
    pub(super) const D6_8: f64 = 0.52780815920542364900561016686e+3;
    pub(super) const D6_9: f64 = -0.11573902539959630126141871134e+2;
    pub(super) const D6_10: f64 = 0.68812326946963000169666922661e+1;
    pub(super) const D6_11: f64 = -0.10006050966910838403183860980e+1;
    pub(super) const D6_12: f64 = 0.77771377980534432092869265740;
    pub(super) const D6_13: f64 = -0.27782057523535084065932004339e+1;
    pub(super) const D6_14: f64 = -0.60196695231264120758267380846e+2;
    pub(super) const D6_15: f64 = 0.84320405506677161018159903784e+2;
    pub(super) const D6_16: f64 = 0.11992291136182789328035130030e+2;
    pub(super) const D7_1: f64 = -0.25693933462703749003312586129e+2;
    pub(super) const D7_6: f64 = -0.15418974869023643374053993627e+3;
    pub(super) const D7_7: f64 = -0.23152937917604549567536039109e+3;
    pub(super) const D7_8: f64 = 0.35763911791061412378285349910e+3;
    pub(super) const D7_9: f64 = 0.93405324183624310003907691704e+2;
    pub(super) const D7_10: f64 = -0.37458323136451633156875139351e+2;
    pub(super) const D7_11: f64 = 0.10409964950896230045147246184e+3;
    pub(super) const D7_12: f64 = 0.29840293426660503123344363579e+2;
    pub(super) const D7_13: f64 = -0.43533456590011143754432175058e+2;
    pub(super) const D7_14: f64 = 0.96324553959188282948394950600e+2;
    pub(super) const D7_15: f64 = -0.39177261675615439165231486172e+2;
    pub(super) const D7_16: f64 = -0.14972683625798562581422125276e+3;
}

use coefficients::*;

/// Stage indices: `k[s - 1]` holds stage `s` of `dop853.f` (1-based), i.e. `k[0]` is
/// `f(t, y)`, `k[1..=11]` the stages 2..12, `k[12]` the FSAL stage `f(t_new, y_new)` and
/// `k[13..=15]` the three extra stages of the dense output.
const STAGES: usize = 16;

/// `out_i = y_i + h · Σ a_j · k[s_j]_i` for the listed `(s_j, a_j)` (summed left to right).
#[inline(always)]
fn combine<const N: usize, const M: usize>(
    out: &mut [f64; N],
    y: &[f64; N],
    h: f64,
    k: &[[f64; N]; STAGES],
    terms: [(usize, f64); M],
) {
    for i in 0..N {
        let mut s = 0.0;
        for (j, a) in terms {
            s += a * k[j][i];
        }
        out[i] = y[i] + h * s;
    }
}

/// `Σ a_j · k[s_j]_i` for the listed `(s_j, a_j)` (summed left to right).
#[inline(always)]
fn dot<const N: usize, const M: usize>(
    k: &[[f64; N]; STAGES],
    i: usize,
    terms: [(usize, f64); M],
) -> f64 {
    let mut s = 0.0;
    for (j, a) in terms {
        s += a * k[j][i];
    }
    s
}

/// Adaptive Dormand–Prince 8(5,3) integrator (Hairer's `DOP853`) with 7th-order dense output
/// and event location: the [`Integrator`] with the DOP853 stepper (its calls are documented
/// there), so a caller switches from [`Dopri5`](crate::Dopri5) by type; it takes the same
/// options ([`Dopri5Options`](crate::Dopri5Options), alias
/// [`Dop853Options`](crate::Dop853Options)). An accepted step costs 12 RHS evaluations (11
/// stages plus the FSAL stage at the new point, reused as the first stage of the next step)
/// plus 3 for the dense output; a rejected step costs 11. See the crate documentation for the
/// error estimator and the step-size control. The 7th-order dense output is on when created;
/// see [`set_dense_output`](Integrator::set_dense_output).
pub type Dop853<const N: usize> = Integrator<Stepper<N>, N>;

impl<const N: usize> Dop853<N> {
    /// Switch the 7th-order dense output on (the default) or off.
    ///
    /// It costs three extra RHS evaluations per accepted step (15 instead of 12). An observer
    /// that only looks at [`DenseStep::t_end`](crate::DenseStep::t_end) and [`DenseStep::y_end`](crate::DenseStep::y_end) does not need it:
    /// with it off, [`DenseStep::eval`](crate::DenseStep::eval) gives the cubic Hermite interpolant of the step
    /// ([`DenseStep::order`](crate::DenseStep::order) 3, exact at both ends). Event location is not affected: a step
    /// in which an event function changes sign always gets the 7th-order dense output.
    pub fn set_dense_output(&mut self, on: bool) {
        self.stepper.dense_output = on;
    }

    /// Whether the 7th-order dense output is computed for every step.
    pub fn dense_output(&self) -> bool {
        self.stepper.dense_output
    }
}

/// The DOP853 stages, state and dense-output coefficients (the [`EmbeddedPair`] of the driver).
#[derive(Clone, Debug)]
pub struct Stepper<const N: usize> {
    /// Compute the 7th-order dense output for every accepted step (else only for steps with
    /// an event sign change).
    dense_output: bool,
    /// Whether the current step has the 7th-order dense output (else the cubic Hermite one).
    dense7: bool,
    /// Stages, see [`STAGES`].
    k: [[f64; N]; STAGES],
    y: [f64; N],
    y_new: [f64; N],
    y_stage: [f64; N],
    /// 8th- minus 5th-order solution, divided by `h`.
    err5: [f64; N],
    /// 8th- minus 3rd-order solution, divided by `h`.
    err3: [f64; N],
    cont: [[f64; N]; 8],
}

impl<const N: usize> Stepper<N> {
    /// Compute stages 2..12 from `self.y` and `self.k[0]`; fills `y_new`, `err5` and `err3`.
    fn stages<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, h: f64) {
        let y = &self.y;
        let ys = &mut self.y_stage;
        let k = &mut self.k;

        combine(ys, y, h, k, [(0, A2_1)]);
        sys.rhs(t + C2 * h, ys, &mut k[1]);
        combine(ys, y, h, k, [(0, A3_1), (1, A3_2)]);
        sys.rhs(t + C3 * h, ys, &mut k[2]);
        combine(ys, y, h, k, [(0, A4_1), (2, A4_3)]);
        sys.rhs(t + C4 * h, ys, &mut k[3]);
        combine(ys, y, h, k, [(0, A5_1), (2, A5_3), (3, A5_4)]);
        sys.rhs(t + C5 * h, ys, &mut k[4]);
        combine(ys, y, h, k, [(0, A6_1), (3, A6_4), (4, A6_5)]);
        sys.rhs(t + C6 * h, ys, &mut k[5]);
        combine(ys, y, h, k, [(0, A7_1), (3, A7_4), (4, A7_5), (5, A7_6)]);
        sys.rhs(t + C7 * h, ys, &mut k[6]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [(0, A8_1), (3, A8_4), (4, A8_5), (5, A8_6), (6, A8_7)]);
        sys.rhs(t + C8 * h, ys, &mut k[7]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [(0, A9_1), (3, A9_4), (4, A9_5), (5, A9_6), (6, A9_7), (7, A9_8)]);
        sys.rhs(t + C9 * h, ys, &mut k[8]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [
            (0, A10_1), (3, A10_4), (4, A10_5), (5, A10_6), (6, A10_7), (7, A10_8), (8, A10_9),
        ]);
        sys.rhs(t + C10 * h, ys, &mut k[9]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [
            (0, A11_1), (3, A11_4), (4, A11_5), (5, A11_6), (6, A11_7), (7, A11_8), (8, A11_9),
            (9, A11_10),
        ]);
        sys.rhs(t + C11 * h, ys, &mut k[10]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [
            (0, A12_1), (3, A12_4), (4, A12_5), (5, A12_6), (6, A12_7), (7, A12_8), (8, A12_9),
            (9, A12_10), (10, A12_11),
        ]);
        sys.rhs(t + h, ys, &mut k[11]);

        for i in 0..N {
            #[rustfmt::skip]
            let bk = dot(k, i, [
                (0, B1), (5, B6), (6, B7), (7, B8), (8, B9), (9, B10), (10, B11), (11, B12),
            ]);
            self.y_new[i] = y[i] + h * bk;
            self.err3[i] = bk - BHH1 * k[0][i] - BHH2 * k[8][i] - BHH3 * k[11][i];
            #[rustfmt::skip]
            let e5 = dot(k, i, [
                (0, ER1), (5, ER6), (6, ER7), (7, ER8), (8, ER9), (9, ER10), (10, ER11),
                (11, ER12),
            ]);
            self.err5[i] = e5;
        }
    }

    /// The three extra stages 14..16 of the dense output (needs `k[12]`, the FSAL stage).
    fn dense_stages<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, h: f64) {
        let y = &self.y;
        let ys = &mut self.y_stage;
        let k = &mut self.k;
        #[rustfmt::skip]
        combine(ys, y, h, k, [
            (0, A14_1), (6, A14_7), (7, A14_8), (8, A14_9), (9, A14_10), (10, A14_11),
            (11, A14_12), (12, A14_13),
        ]);
        sys.rhs(t + C14 * h, ys, &mut k[13]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [
            (0, A15_1), (5, A15_6), (6, A15_7), (7, A15_8), (10, A15_11), (11, A15_12),
            (12, A15_13), (13, A15_14),
        ]);
        sys.rhs(t + C15 * h, ys, &mut k[14]);
        #[rustfmt::skip]
        combine(ys, y, h, k, [
            (0, A16_1), (5, A16_6), (6, A16_7), (7, A16_8), (8, A16_9), (12, A16_13),
            (13, A16_14), (14, A16_15),
        ]);
        sys.rhs(t + C16 * h, ys, &mut k[15]);
    }

    /// Error estimate of `dop853.f`: with `sk_i = atol + rtol·max(|y_i|, |y_new_i|)`,
    /// `e5 = Σ (err5_i/sk_i)²` and `e3 = Σ (err3_i/sk_i)²`, it is
    /// `|h| · e5 / sqrt(N · (e5 + 0.01·e3))`, i.e. `E5² / sqrt(E5² + 0.01·E3²)` for the
    /// weighted RMS norms `E5`, `E3` of the two embedded error estimates (NaN propagates).
    fn error_norm(&self, h: f64, tol: Tolerances) -> f64 {
        if N == 0 {
            return 0.0;
        }
        let Tolerances { rtol, atol } = tol;
        let mut e5 = 0.0;
        let mut e3 = 0.0;
        for i in 0..N {
            let sk =
                atol + rtol * crate::math::fabs(self.y[i]).max(crate::math::fabs(self.y_new[i]));
            let a = self.err5[i] / sk;
            e5 += a * a;
            let b = self.err3[i] / sk;
            e3 += b * b;
        }
        let mut deno = e5 + 0.01 * e3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        crate::math::fabs(h) * e5 * crate::math::sqrt(1.0 / (N as f64 * deno))
    }

    /// Coefficients of the continuous extension over the accepted step of size `h`
    /// (`CONTD8` layout). With `full` false only the first four (cubic Hermite) are set.
    fn dense_coefficients(&mut self, h: f64, full: bool) {
        let k = &self.k;
        for i in 0..N {
            let ydiff = self.y_new[i] - self.y[i];
            let bspl = h * k[0][i] - ydiff;
            self.cont[0][i] = self.y[i];
            self.cont[1][i] = ydiff;
            self.cont[2][i] = bspl;
            self.cont[3][i] = ydiff - h * k[12][i] - bspl;
        }
        if !full {
            return;
        }
        for i in 0..N {
            #[rustfmt::skip]
            let d4 = dot(k, i, [
                (0, D4_1), (5, D4_6), (6, D4_7), (7, D4_8), (8, D4_9), (9, D4_10), (10, D4_11),
                (11, D4_12), (12, D4_13), (13, D4_14), (14, D4_15), (15, D4_16),
            ]);
            #[rustfmt::skip]
            let d5 = dot(k, i, [
                (0, D5_1), (5, D5_6), (6, D5_7), (7, D5_8), (8, D5_9), (9, D5_10), (10, D5_11),
                (11, D5_12), (12, D5_13), (13, D5_14), (14, D5_15), (15, D5_16),
            ]);
            #[rustfmt::skip]
            let d6 = dot(k, i, [
                (0, D6_1), (5, D6_6), (6, D6_7), (7, D6_8), (8, D6_9), (9, D6_10), (10, D6_11),
                (11, D6_12), (12, D6_13), (13, D6_14), (14, D6_15), (15, D6_16),
            ]);
            #[rustfmt::skip]
            let d7 = dot(k, i, [
                (0, D7_1), (5, D7_6), (6, D7_7), (7, D7_8), (8, D7_9), (9, D7_10), (10, D7_11),
                (11, D7_12), (12, D7_13), (13, D7_14), (14, D7_15), (15, D7_16),
            ]);
            self.cont[4][i] = h * d4;
            self.cont[5][i] = h * d5;
            self.cont[6][i] = h * d6;
            self.cont[7][i] = h * d7;
        }
    }
}

impl<const N: usize> EmbeddedPair<N> for Stepper<N> {
    fn fresh() -> Self {
        Self {
            dense_output: true,
            dense7: false,
            k: [[0.0; N]; STAGES],
            y: [0.0; N],
            y_new: [0.0; N],
            y_stage: [0.0; N],
            err5: [0.0; N],
            err3: [0.0; N],
            cont: [[0.0; N]; 8],
        }
    }

    // Step-size controller (Hairer's DOP853 defaults: SAFE = 0.9, FAC1 = 0.333, FAC2 = 6,
    // BETA = 0, i.e. a plain I-controller with exponent 1/8).
    const SAFETY: f64 = 0.9;
    const FAC_MIN: f64 = 0.333;
    const FAC_MAX: f64 = 6.0;
    const BETA: f64 = 0.0;
    const EXPO1: f64 = 1.0 / 8.0 - Self::BETA * 0.2;
    // `HINIT` with `IORD = 8`.
    const HINIT_EXPONENT: f64 = 1.0 / 8.0;
    const STEP_EVALS: u64 = 11;
    const ACCEPT_BEFORE_EVENTS: bool = false;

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
        _t_new: f64,
        tol: Tolerances,
    ) -> (f64, bool) {
        self.stages(sys, t, h);
        let err = self.error_norm(h, tol);
        (err, err.is_finite() && all_finite(&self.y_new))
    }

    fn complete<S: OdeSystem<N>>(&mut self, sys: &mut S, t_new: f64, stats: &mut Stats) -> bool {
        // The FSAL stage (the first stage of the next step).
        sys.rhs(t_new, &self.y_new, &mut self.k[12]);
        stats.rhs_evals += 1;
        all_finite(&self.k[12])
    }

    fn dense_stages<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        crossing: bool,
        stats: &mut Stats,
    ) -> bool {
        // The 7th-order dense output: always, or only where an event must be located.
        self.dense7 = self.dense_output || crossing;
        if !self.dense7 {
            return true;
        }
        Stepper::dense_stages(self, sys, t, h);
        stats.rhs_evals += 3;
        self.k[13..].iter().all(|k| all_finite(k))
    }

    fn dense_coefficients(&mut self, h: f64) {
        Stepper::dense_coefficients(self, h, self.dense7);
    }

    fn rcont(&self) -> Rcont<'_, N> {
        if self.dense7 {
            Rcont::Dop853(&self.cont)
        } else {
            Rcont::Hermite3(&self.cont)
        }
    }

    fn y(&self) -> &[f64; N] {
        &self.y
    }

    fn y_new(&self) -> &[f64; N] {
        &self.y_new
    }

    fn advance(&mut self) {
        self.y = self.y_new;
        self.k[0] = self.k[12];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DenseStep, Dopri5Options};

    /// The Butcher tableau as (c_i, [(stage j, a_ij)]) for the stages 2..16 (1-based `j`).
    #[rustfmt::skip]
    fn rows() -> [(f64, &'static [(usize, f64)]); 15] {
        [
            (C2, &[(1, A2_1)]),
            (C3, &[(1, A3_1), (2, A3_2)]),
            (C4, &[(1, A4_1), (3, A4_3)]),
            (C5, &[(1, A5_1), (3, A5_3), (4, A5_4)]),
            (C6, &[(1, A6_1), (4, A6_4), (5, A6_5)]),
            (C7, &[(1, A7_1), (4, A7_4), (5, A7_5), (6, A7_6)]),
            (C8, &[(1, A8_1), (4, A8_4), (5, A8_5), (6, A8_6), (7, A8_7)]),
            (C9, &[(1, A9_1), (4, A9_4), (5, A9_5), (6, A9_6), (7, A9_7), (8, A9_8)]),
            (C10, &[(1, A10_1), (4, A10_4), (5, A10_5), (6, A10_6), (7, A10_7), (8, A10_8),
                    (9, A10_9)]),
            (C11, &[(1, A11_1), (4, A11_4), (5, A11_5), (6, A11_6), (7, A11_7), (8, A11_8),
                    (9, A11_9), (10, A11_10)]),
            (1.0, &[(1, A12_1), (4, A12_4), (5, A12_5), (6, A12_6), (7, A12_7), (8, A12_8),
                    (9, A12_9), (10, A12_10), (11, A12_11)]),
            (1.0, &[(1, B1), (6, B6), (7, B7), (8, B8), (9, B9), (10, B10), (11, B11),
                    (12, B12)]),
            (C14, &[(1, A14_1), (7, A14_7), (8, A14_8), (9, A14_9), (10, A14_10),
                    (11, A14_11), (12, A14_12), (13, A14_13)]),
            (C15, &[(1, A15_1), (6, A15_6), (7, A15_7), (8, A15_8), (11, A15_11),
                    (12, A15_12), (13, A15_13), (14, A15_14)]),
            (C16, &[(1, A16_1), (6, A16_6), (7, A16_7), (8, A16_8), (9, A16_9), (13, A16_13),
                    (14, A16_14), (15, A16_15)]),
        ]
    }

    /// c_j of stage j (1-based).
    fn c(j: usize) -> f64 {
        if j == 1 { 0.0 } else { rows()[j - 2].0 }
    }

    /// Σ w_j c_j^q over the given weights.
    fn moment(w: &[(usize, f64)], q: i32) -> f64 {
        w.iter().map(|&(j, b)| b * c(j).powi(q)).sum()
    }

    #[test]
    fn butcher_tableau_is_consistent() {
        for (i, (ci, a)) in rows().into_iter().enumerate() {
            let s: f64 = a.iter().map(|&(_, x)| x).sum();
            let scale: f64 = a.iter().map(|&(_, x)| x.abs()).sum();
            assert!(
                (s - ci).abs() <= 4.0 * f64::EPSILON * scale,
                "stage {}: row sum {s} != c {ci}",
                i + 2
            );
        }
    }

    #[test]
    fn weights_satisfy_quadrature_conditions() {
        // 8th order: Σ b_j c_j^q = 1/(q+1) for q = 0..7 (and not for q = 8).
        let b = rows()[11].1;
        for q in 0..8 {
            let m = moment(b, q);
            assert!(
                (m - 1.0 / f64::from(q + 1)).abs() < 1e-14,
                "b, q = {q}: {m}"
            );
        }
        assert!((moment(b, 8) - 1.0 / 9.0).abs() > 1e-6);
        // 3rd-order weights BHH (stages 1, 9, 12): q = 0..2.
        let bhh = [(1, BHH1), (9, BHH2), (12, BHH3)];
        for q in 0..3 {
            let m = moment(&bhh, q);
            assert!(
                (m - 1.0 / f64::from(q + 1)).abs() < 1e-15,
                "bhh, q = {q}: {m}"
            );
        }
        // ER = b - b̂ with the 5th-order weights b̂: Σ ER_j c_j^q = 0 for q = 0..4, not for 5.
        let er = [
            (1, ER1),
            (6, ER6),
            (7, ER7),
            (8, ER8),
            (9, ER9),
            (10, ER10),
            (11, ER11),
            (12, ER12),
        ];
        for q in 0..5 {
            let m = moment(&er, q);
            assert!(m.abs() < 1e-15, "er, q = {q}: {m}");
        }
        assert!(moment(&er, 5).abs() > 1e-5);
    }

    /// y' = (q+1) t^q, y(0) = 0, i.e. y = t^(q+1).
    struct Power(i32);
    impl OdeSystem<1> for Power {
        fn rhs(&mut self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
            dydt[0] = f64::from(self.0 + 1) * t.powi(self.0);
        }
    }

    #[test]
    fn fixed_step_is_exact_for_degree_eight_solution() {
        let mut s = Dop853::<1>::new(Dopri5Options::default());
        let mut y = [0.0];
        let err = s.step_fixed(&mut Power(7), 0.0, &mut y, 1.0);
        assert!((y[0] - 1.0).abs() < 1e-14, "y = {}", y[0]);
        assert!(err.is_finite());
        // ... but not for degree nine.
        let mut y = [0.0];
        s.step_fixed(&mut Power(8), 0.0, &mut y, 1.0);
        assert!((y[0] - 1.0).abs() > 1e-6, "y = {}", y[0]);
    }

    /// Take one step of `Power(q)` over [0, h] and build its dense output.
    fn dense_step(s: &mut Dop853<1>, q: i32, h: f64, full: bool) {
        let mut sys = Power(q);
        let mut y = [0.0];
        s.step_fixed(&mut sys, 0.0, &mut y, h);
        let s = &mut s.stepper;
        sys.rhs(h, &s.y_new, &mut s.k[12]);
        if full {
            s.dense_stages(&mut sys, 0.0, h);
        }
        s.dense_coefficients(h, full);
    }

    #[test]
    fn dense_output_is_exact_for_degree_seven_solution() {
        let mut s = Dop853::<1>::new(Dopri5Options::default());
        let h = 0.5;
        for q in 0..7 {
            dense_step(&mut s, q, h, true);
            let d = DenseStep {
                t_old: 0.0,
                h,
                t_end: h,
                rcont: Rcont::Dop853(&s.stepper.cont),
                y_end: &s.stepper.y_new,
            };
            assert_eq!(d.order(), 7);
            let mut out = [0.0];
            d.eval(0.0, &mut out);
            assert_eq!(out[0], 0.0);
            d.eval(h, &mut out);
            assert!((out[0] - s.stepper.y_new[0]).abs() < 1e-16);
            for j in 1..10 {
                let t = h * f64::from(j) / 10.0;
                d.eval(t, &mut out);
                let exact = t.powi(q + 1);
                assert!(
                    (out[0] - exact).abs() < 1e-15,
                    "q = {q}: dense({t}) = {}, exact {exact}",
                    out[0]
                );
            }
        }
        // Degree eight is not reproduced inside the step.
        dense_step(&mut s, 7, h, true);
        let d = DenseStep {
            t_old: 0.0,
            h,
            t_end: h,
            rcont: Rcont::Dop853(&s.stepper.cont),
            y_end: &s.stepper.y_new,
        };
        let mut out = [0.0];
        d.eval(0.5 * h, &mut out);
        assert!((out[0] - (0.5 * h).powi(8)).abs() > 1e-9);
    }

    #[test]
    fn hermite_fallback_is_exact_for_cubics() {
        let mut s = Dop853::<1>::new(Dopri5Options::default());
        let h = 0.5;
        dense_step(&mut s, 2, h, false);
        let d = DenseStep {
            t_old: 0.0,
            h,
            t_end: h,
            rcont: Rcont::Hermite3(&s.stepper.cont),
            y_end: &s.stepper.y_new,
        };
        assert_eq!(d.order(), 3);
        let mut out = [0.0];
        for j in 0..=10 {
            let t = h * f64::from(j) / 10.0;
            d.eval(t, &mut out);
            assert!(
                (out[0] - t.powi(3)).abs() < 1e-15,
                "dense({t}) = {}",
                out[0]
            );
        }
    }
}
