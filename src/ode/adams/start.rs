//! High-order restart: after a discontinuity the multistep history is rebuilt from one
//! Runge–Kutta step instead of climbing from order 1.
//!
//! A restart clears the difference table, and S&G's start-up then doubles a step that
//! must begin at `~√tol` (order 1) while raising the order one per step. At the tight
//! tolerances of the shooting problems the estimates of the first, tiny steps are at the
//! round-off floor, the start-up phase ends at order 4–5, and the order then rises only
//! after `k + 1` constant steps: a switch of a bang-bang flight cost ~78 evaluations of the
//! right-hand side more than the steady steps over the same interval (47 % of a flight).
//!
//! Here, at a restart of an integration that had already been stepping (so a step size of
//! the solution's own scale is known), the first step is one step of Dormand and Prince's
//! 8(5,3) pair (DOP853: Hairer, Nørsett & Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., Springer 1993, §II.10 and the code `dop853.f`) over `H`, with the
//! same error weights as the Adams steps and its 7th-order continuous extension. The
//! right-hand side is evaluated at `m` equally spaced nodes of `[t, t + H]` (the two ends
//! are stages 1 and 13, the `m − 2` inner states come from the continuous extension), and
//! the modified divided differences of those values — for equal spacing `δ = H/(m − 1)`
//! the backward differences `φ_{i+1} = ∇^i f` with `ψ_i = i δ` — become the difference
//! table of an Adams step of order `m − 1` that ends at `t + H`. Its INTRP polynomial is
//! the dense output on `[t, t + H]` (events are located on it as on any step), and the next
//! Adams steps continue from that table in the start-up phase (order and step raised until
//! an estimate says otherwise).
//!
//! Cost: 11 new stages, the last one (`f(t + H, y(t + H))`), 3 stages of the continuous
//! extension and `m − 2` node evaluations: `13 + m` = 22 evaluations with `m = 9`. On the
//! SPSD₁ flight (four switches) one revolution went from 669 to 475 evaluations.
//!
//! The constants were chosen by measurement on the SPSD₁ solve (m = 6…13, the first `H`
//! 1.5–4 times the step planned before the restart, the next Adams step 1–2 node
//! spacings): from m = 8 to 10 the work differs by ±2 %, below 8 the table is too short
//! for the order the tolerance wants and rejections multiply.

use super::{Adams, EPS, LAST_STEP_STRETCH};
use crate::ode::{OdeError, OdeSystem};

/// Nodes of the rebuilt history (the restart continues at order `RK_START_NODES − 1`).
pub(super) const RK_START_NODES: usize = 9;
/// First guess of `H` as a multiple of the step size planned before the restart.
const RK_FIRST_GUESS: f64 = 2.5;
/// The Adams step after the Runge–Kutta step, as a multiple of the node spacing.
const RK_NEXT_STEP: f64 = 1.5;

/// The most `H` may be, as a multiple of the step size planned before the restart, when
/// the previous Runge–Kutta start proposes more.
const RK_MAX_GUESS: f64 = 4.0;

/// Buffers of the Runge–Kutta start, kept between restarts.
#[derive(Debug, Clone, Default)]
pub(super) struct RkStart {
    /// Whether the next step is the Runge–Kutta step.
    pub(super) pending: bool,
    /// Size of the step to try.
    pub(super) h_try: f64,
    /// The step size the last Runge–Kutta step's error proposed (for the next restart).
    pub(super) h_next: Option<f64>,
    /// Stages `k_1 … k_16`, `16·dim`.
    k: Vec<f64>,
    /// Stage state.
    y: Vec<f64>,
    /// Continuous-extension coefficients, `8·dim`.
    cont: Vec<f64>,
    /// Right-hand side at the nodes, `RK_START_NODES·dim`.
    nodes: Vec<f64>,
}

impl RkStart {
    /// Arms the Runge–Kutta step of a restart, from the step size `planned` before it
    /// (`None` at a first start: the ordinary start-up runs).
    pub(super) fn arm(&mut self, planned: Option<f64>, allowed: bool) {
        self.pending = false;
        let Some(hp) = planned.filter(|h| h.is_finite() && *h > 0.0) else {
            return;
        };
        if !allowed {
            return;
        }
        self.h_try = self
            .h_next
            .map_or(RK_FIRST_GUESS * hp, |h| h.min(RK_MAX_GUESS * hp));
        self.pending = true;
    }
}

/// Weighted max norms `(‖e₅‖, ‖e₃‖)` of the two embedded error estimators and the
/// combined DOP853 error `|h|·e₅²/√(e₅² + 0.01·e₃²)` (Hairer's, in the max norm).
fn dop853_error(h: f64, e5: f64, e3: f64) -> f64 {
    let deno = e5 * e5 + 0.01 * e3 * e3;
    if deno > 0.0 {
        h.abs() * e5 * e5 / deno.sqrt()
    } else {
        0.0
    }
}

impl Adams {
    /// The Runge–Kutta start (see the module docs): one accepted DOP853 step toward
    /// `t_end` (never beyond), after which the stepper stands at its end with a difference
    /// table of order `RK_START_NODES − 1`. Returns whether it landed on `t_end`.
    pub(super) fn rk_start_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t_end: f64,
    ) -> Result<bool, OdeError> {
        let dim = self.dim;
        let mut rk = std::mem::take(&mut self.rk);
        rk.pending = false;
        rk.k.resize(16 * dim, 0.0);
        rk.y.resize(dim, 0.0);
        rk.cont.resize(8 * dim, 0.0);
        rk.nodes.resize(RK_START_NODES * dim, 0.0);
        let r = self.rk_block(sys, t_end, &mut rk);
        self.rk = rk;
        r
    }

    fn rk_block<S: OdeSystem>(
        &mut self,
        sys: &S,
        t_end: f64,
        rk: &mut RkStart,
    ) -> Result<bool, OdeError> {
        let dim = self.dim;
        let m = RK_START_NODES;
        let t0 = self.t_base;
        let dir = if t_end > t0 { 1.0 } else { -1.0 };
        let remaining = (t_end - t0).abs();
        let mut hmag = rk.h_try.min(self.opts.h_max);
        let RkStart {
            k, y, cont, nodes, ..
        } = rk;
        // Stage 1 is f(t0, y0), evaluated by the restart.
        k[..dim].copy_from_slice(&self.phi[..dim]);
        let (h, t_new, last, err) = loop {
            self.attempts += 1;
            if self.attempts > self.opts.max_steps {
                return Err(OdeError::MaxSteps {
                    t: t0,
                    h: dir * hmag,
                    max_steps: self.opts.max_steps,
                });
            }
            let last = remaining <= hmag * LAST_STEP_STRETCH;
            let h = if last { t_end - t0 } else { dir * hmag };
            let t_new = if last { t_end } else { t0 + h };
            for s in 1..12 {
                self.rk_stage(sys, s, h, k, y)?;
            }
            // The 8th-order solution into `p`, and the two error estimators.
            let (mut e5, mut e3) = (0.0f64, 0.0f64);
            for l in 0..dim {
                let mut inc = 0.0;
                let mut r5 = 0.0;
                for j in 0..12 {
                    let kj = k[j * dim + l];
                    inc += B[j] * kj;
                    r5 += ER[j] * kj;
                }
                self.p[l] = self.y_base[l] + h * inc;
                let r3 = inc - BHH[0] * k[l] - BHH[1] * k[8 * dim + l] - BHH[2] * k[11 * dim + l];
                let inv = 1.0 / self.wt[l];
                e5 = e5.max((r5 * inv).abs());
                e3 = e3.max((r3 * inv).abs());
            }
            let err = dop853_error(h, e5, e3);
            if err <= 1.0 {
                break (h, t_new, last, err);
            }
            self.stats.rejected_steps += 1;
            let fac = if err.is_finite() {
                (err.powf(0.125) / 0.9).min(3.0)
            } else {
                3.0
            };
            hmag /= fac;
            if hmag < 4.0 * EPS * t0.abs() || hmag == 0.0 {
                return Err(OdeError::StepTooSmall {
                    t: t0,
                    h: dir * hmag,
                });
            }
        };
        // Stage 13: f at the new point (first same as last).
        {
            let (_, out) = k.split_at_mut(12 * dim);
            sys.rhs(t_new, &self.p, &mut out[..dim]);
            self.stats.rhs_evals += 1;
            if !out[..dim].iter().all(|v| v.is_finite()) {
                return Err(OdeError::NonFinite { t: t_new, h });
            }
        }
        // Stages 14–16 of the continuous extension.
        for s in 13..16 {
            self.rk_stage(sys, s, h, k, y)?;
        }
        for l in 0..dim {
            let ydiff = self.p[l] - self.y_base[l];
            let bspl = h * k[l] - ydiff;
            cont[l] = self.y_base[l];
            cont[dim + l] = ydiff;
            cont[2 * dim + l] = bspl;
            cont[3 * dim + l] = ydiff - h * k[12 * dim + l] - bspl;
            for (r, d) in D.iter().enumerate() {
                let s: f64 = (0..16).map(|j| d[j] * k[j * dim + l]).sum();
                cont[(4 + r) * dim + l] = h * s;
            }
        }
        // f at the nodes t0 + j·δ, j = 0..m−1 (stored last node first).
        nodes[(m - 1) * dim..m * dim].copy_from_slice(&k[..dim]);
        nodes[..dim].copy_from_slice(&k[12 * dim..13 * dim]);
        for j in 1..m - 1 {
            let th = j as f64 / (m - 1) as f64;
            let th1 = 1.0 - th;
            for l in 0..dim {
                let c = |r: usize| cont[r * dim + l];
                let conpar = c(4) + th * (c(5) + th1 * (c(6) + th * c(7)));
                y[l] = c(0) + th * (c(1) + th1 * (c(2) + th * (c(3) + th1 * conpar)));
            }
            let t = t0 + th * h;
            let slot = (m - 1 - j) * dim;
            sys.rhs(t, y, &mut nodes[slot..slot + dim]);
            self.stats.rhs_evals += 1;
            if !nodes[slot..slot + dim].iter().all(|v| v.is_finite()) {
                return Err(OdeError::NonFinite { t, h });
            }
        }
        // The difference table at t_new: φ_{i+1} = ∇^i f, ψ_i = i·δ.
        let delta = h / (m - 1) as f64;
        self.phi.iter_mut().for_each(|v| *v = 0.0);
        let mut vals = [0.0; RK_START_NODES];
        for l in 0..dim {
            for (i, v) in vals.iter_mut().enumerate() {
                *v = nodes[i * dim + l];
            }
            self.phi[l] = vals[0];
            for level in 1..m {
                for i in 0..m - level {
                    vals[i] -= vals[i + 1];
                }
                self.phi[level * dim + l] = vals[0];
            }
        }
        for i in 1..m {
            self.psi[i] = i as f64 * delta;
        }
        self.yp.copy_from_slice(&k[12 * dim..13 * dim]);
        self.comp_corr.iter_mut().for_each(|v| *v = 0.0);
        self.comp_pred.iter_mut().for_each(|v| *v = 0.0);
        self.t_prev = t0;
        self.t_base = t_new;
        std::mem::swap(&mut self.y_base, &mut self.p);
        self.t_cur = t_new;
        self.y_cur.copy_from_slice(&self.y_base);
        self.kold = m - 1;
        self.k = m - 1;
        self.ns = 0;
        self.hold = 0.0;
        self.phase1 = true;
        self.h = dir * delta.abs() * RK_NEXT_STEP;
        self.h_unset = false;
        self.stats.accepted_steps += 1;
        self.stats.max_order_used = self.stats.max_order_used.max(self.kold);
        let fac = (err.powf(0.125) / 0.9).clamp(1.0 / 6.0, 3.0);
        rk.h_next = Some(h.abs() / fac);
        Ok(last)
    }

    /// Stage `s` (0-based) of the DOP853 step `h` from `(t_base, y_base)`.
    fn rk_stage<S: OdeSystem>(
        &mut self,
        sys: &S,
        s: usize,
        h: f64,
        k: &mut [f64],
        y: &mut [f64],
    ) -> Result<(), OdeError> {
        let dim = self.dim;
        let t = self.t_base + C[s] * h;
        let a = &A[s];
        for l in 0..dim {
            let mut acc = 0.0;
            for (j, &ajs) in a.iter().enumerate().take(s) {
                if ajs != 0.0 {
                    acc += ajs * k[j * dim + l];
                }
            }
            y[l] = self.y_base[l] + h * acc;
        }
        let out = &mut k[s * dim..(s + 1) * dim];
        sys.rhs(t, y, out);
        self.stats.rhs_evals += 1;
        if !out.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite { t, h });
        }
        Ok(())
    }
}

// The DOP853 coefficients of Dormand & Prince (Prince & Dormand 1981; Hairer, Nørsett &
// Wanner 1993, `dop853.f`), rounded to f64.

/// `a_{s,j}` (row `s − 1`, column `j − 1`) of stages 2–12 and 14–16; row 13 (the
/// first-same-as-last stage at `t + h`) is [`B`].
const A: [[f64; 15]; 16] = [
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.05260015195876773,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0197250569845379,
        0.0591751709536137,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.02958758547680685,
        0.0,
        0.08876275643042054,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.056167502283047954,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.25350021021662483,
        -0.2462390374708025,
        -0.12419142326381637,
        0.15329179827876568,
        0.00820105229563469,
        0.007567897660545699,
        -0.008298,
        0.0,
        0.0,
    ],
    [
        0.03183464816350214,
        0.0,
        0.0,
        0.0,
        0.0,
        0.028300909672366776,
        0.053541988307438566,
        -0.05492374857139099,
        0.0,
        0.0,
        -0.00010834732869724932,
        0.0003825710908356584,
        -0.00034046500868740456,
        0.1413124436746325,
        0.0,
    ],
    [
        -0.42889630158379194,
        0.0,
        0.0,
        0.0,
        0.0,
        -4.697621415361164,
        7.683421196062599,
        4.06898981839711,
        0.3567271874552811,
        0.0,
        0.0,
        0.0,
        -0.0013990241651590145,
        2.9475147891527724,
        -9.15095847217987,
    ],
];
/// Nodes `c_s`; `c_12 = c_13 = 1` (ode_solvers 0.6.2 has 0 there: see STYLE.md).
const C: [f64; 16] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    1.0,
    0.1,
    0.2,
    0.7777777777777778,
];
/// Weights of the 8th-order solution.
const B: [f64; 12] = [
    0.054293734116568765,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    0.3111643669578199,
    -0.1521609496625161,
    0.20136540080403034,
    0.04471061572777259,
];
/// The 3rd-order embedded weights on stages 1, 9, 12 (`bhh`).
const BHH: [f64; 3] = [0.2440944881889764, 0.7338466882816118, 0.022058823529411766];
/// The 5th-order error estimator `er_s`, stages 1–12.
const ER: [f64; 12] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
];
/// Dense-output coefficients `d_{r,s}` (`r = 4..7`), stages 1–16.
const D: [[f64; 16]; 4] = [
    [
        -8.428938276109013,
        0.0,
        0.0,
        0.0,
        0.0,
        0.5667149535193777,
        -3.0689499459498917,
        2.38466765651207,
        2.117034582445028,
        -0.871391583777973,
        2.2404374302607883,
        0.6315787787694688,
        -0.08899033645133331,
        18.148505520854727,
        -9.194632392478356,
        -4.436036387594894,
    ],
    [
        10.427508642579134,
        0.0,
        0.0,
        0.0,
        0.0,
        242.28349177525817,
        165.20045171727028,
        -374.5467547226902,
        -22.113666853125306,
        7.733432668472264,
        -30.674084731089398,
        -9.332130526430229,
        15.697238121770845,
        -31.139403219565178,
        -9.35292435884448,
        35.81684148639408,
    ],
    [
        19.985053242002433,
        0.0,
        0.0,
        0.0,
        0.0,
        -387.0373087493518,
        -189.17813819516758,
        527.8081592054236,
        -11.57390253995963,
        6.8812326946963,
        -1.0006050966910838,
        0.7777137798053443,
        -2.778205752353508,
        -60.19669523126412,
        84.32040550667716,
        11.99229113618279,
    ],
    [
        -25.69393346270375,
        0.0,
        0.0,
        0.0,
        0.0,
        -154.18974869023643,
        -231.5293791760455,
        357.6391179106141,
        93.40532418362432,
        -37.45832313645163,
        104.0996495089623,
        29.8402934266605,
        -43.53345659001114,
        96.32455395918828,
        -39.17726167561544,
        -149.72683625798564,
    ],
];
