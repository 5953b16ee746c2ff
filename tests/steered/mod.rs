//! The attitude-steered ideal sail: `smartdust::ocp::steered_generated` (written by
//! `tools/derive_steered.py`) and `smartdust::thrust::steered` checked by machine.
//!
//! * `analytic_*`: McInnes' cone-angle law against brute-force maximisation of
//!   `cos²α cos(α̃ − α)`; `α = 0` against the Sun-pointing (SPSD) rates and costates;
//!   the primer against the chain rule through `h1` and `∂H/∂α`.
//! * `ad_*`: every generated function against num-dual automatic differentiation of a
//!   hand-written generic sail Hamiltonian built on `smartdust::model::rates_rt`, and
//!   `optimal_alpha` against brute-force maximisation of that Hamiltonian.
//! * `fd_*`: fourth-order central differences of the generated lower-order functions.
//!
//! States are random and physically meaningful (proptest), as in `tests/costates`, in
//! units `L = a0`, `T = sqrt(a0³/μ)`: `a ∈ [0.7, 1.3]`, `e ∈ [0.05, 0.8]`,
//! `ω ∈ [−0.5, 0.5]`, `t ∈ [0, 7]`, `ν ∈ [0, 2π]`, `λ_i ∈ [−10, 10]`,
//! `a_c ∈ [1e-4, 5e-3]`, `α ∈ [−π/2, π/2]`, `μ = 1`, `Ω⊕ = 0.0113`.

use std::cell::Cell;
use std::f64::consts::{FRAC_PI_2, PI};

use num_dual::{Dual64, DualNum, HyperDual64};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use smartdust::model::{rates, rates_rt, sun_pointing_components, Dynamics};
use smartdust::ocp::generated;
use smartdust::ocp::steered_generated::{exact, paper};
use smartdust::thrust::steered::{
    locally_optimal_cone_angle, optimal_alpha, optimal_alpha_counted, primer_angle_from_sun_line,
    sail_components, sail_work_fraction,
};

const MU: f64 = 1.0;
const OM: f64 = 0.0113;
/// Relative tolerance against automatic differentiation.
const AD_RTOL: f64 = 1e-10;
/// Relative tolerance against central differences.
const FD_RTOL: f64 = 1e-6;
/// Tolerance on cone angles against brute-force maximisation, rad.
const ALPHA_TOL: f64 = 1e-9;
const CASES: u32 = 512;

type Vec4Fn = fn(f64, &[f64; 4], f64, f64, f64, f64) -> [f64; 4];
type Mat4Fn = fn(f64, &[f64; 4], f64, f64, f64, f64) -> [[f64; 4]; 4];
type LamScalarFn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64, f64) -> f64;
type LamVec2Fn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64, f64) -> [f64; 2];
type LamVec4Fn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64, f64) -> [f64; 4];

/// One dynamics variant: its generated steered-sail functions.
struct Variant {
    dynamics: Dynamics,
    state_rhs: Vec4Fn,
    jac_x: Mat4Fn,
    df_dac: Vec4Fn,
    hamiltonian: LamScalarFn,
    costate_rhs: LamVec4Fn,
    h1: LamScalarFn,
    primer: LamVec2Fn,
    dh_dalpha: LamScalarFn,
    d2h_dalpha2: LamScalarFn,
}

const PAPER: Variant = Variant {
    dynamics: Dynamics::Paper,
    state_rhs: paper::state_rhs,
    jac_x: paper::jac_x,
    df_dac: paper::df_dac,
    hamiltonian: paper::hamiltonian,
    costate_rhs: paper::costate_rhs,
    h1: paper::h1,
    primer: paper::primer,
    dh_dalpha: paper::dh_dalpha,
    d2h_dalpha2: paper::d2h_dalpha2,
};

const EXACT: Variant = Variant {
    dynamics: Dynamics::Exact,
    state_rhs: exact::state_rhs,
    jac_x: exact::jac_x,
    df_dac: exact::df_dac,
    hamiltonian: exact::hamiltonian,
    costate_rhs: exact::costate_rhs,
    h1: exact::h1,
    primer: exact::primer,
    dh_dalpha: exact::dh_dalpha,
    d2h_dalpha2: exact::d2h_dalpha2,
};

#[derive(Debug, Clone, Copy)]
struct Case {
    nu: f64,
    x: [f64; 4],
    lam: [f64; 4],
    ac: f64,
    alpha: f64,
}

impl Case {
    /// The six differentiation variables `[a, e, ω, t, a_c, α]`.
    fn vars(&self) -> [f64; 6] {
        [
            self.x[0], self.x[1], self.x[2], self.x[3], self.ac, self.alpha,
        ]
    }

    fn with_vars(&self, v: [f64; 6]) -> Case {
        Case {
            x: [v[0], v[1], v[2], v[3]],
            ac: v[4],
            alpha: v[5],
            ..*self
        }
    }
}

fn cases() -> impl Strategy<Value = Case> {
    let l = || -10.0..=10.0f64;
    (
        0.0..=std::f64::consts::TAU,
        (0.7..=1.3f64, 0.05..=0.8f64, -0.5..=0.5f64, 0.0..=7.0f64),
        (l(), l(), l(), l()),
        1e-4..=5e-3f64,
        -FRAC_PI_2..=FRAC_PI_2,
    )
        .prop_map(|(nu, (a, e, w, t), (la, le, lw, lt), ac, alpha)| Case {
            nu,
            x: [a, e, w, t],
            lam: [la, le, lw, lt],
            ac,
            alpha,
        })
}

/// Runs `check` on random values and prints the largest error it reported.
fn run_with<T: std::fmt::Debug>(
    name: &str,
    strategy: impl Strategy<Value = T>,
    check: impl Fn(&T) -> Result<f64, TestCaseError>,
) {
    crate::property::run_fixed_seed(name, CASES, strategy, check);
}

fn run(name: &str, check: impl Fn(&Case) -> Result<f64, TestCaseError>) {
    run_with(name, cases(), check);
}

/// Relative error `|got − want| / max(|want|, floor)`, failing above `rtol`.
fn rel(what: &str, got: f64, want: f64, floor: f64, rtol: f64) -> Result<f64, TestCaseError> {
    let err = (got - want).abs() / want.abs().max(floor).max(f64::MIN_POSITIVE);
    if err.is_nan() || err > rtol {
        return Err(TestCaseError::fail(format!(
            "{what}: got {got:e}, want {want:e}, floor {floor:e}, rel err {err:e} > {rtol:e}"
        )));
    }
    Ok(err)
}

/// `Σ_k λ_k g_k` and the magnitude of its terms `Σ_k |λ_k g_k|`.
fn lam_dot(lam: &[f64; 4], g: impl Fn(usize) -> f64) -> (f64, f64) {
    (0..4).fold((0.0, 0.0), |(s, m), k| {
        let term = lam[k] * g(k);
        (s + term, m + term.abs())
    })
}

/// `1e-4` of the largest entry of a row (see `tests/costates`).
fn row_floor(row: &[f64]) -> f64 {
    1e-4 * row.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

// ------------------------------------------------------- hand-written reference

/// `(a_r, a_t)` of the ideal sail, written independently of the library: the Sun→sail
/// line is at `φ = π − ν + Ω⊕ t − ω` from `î_r` (eqs 6–8), the normal at `φ + α`, and
/// `a = a_c cos²α n̂`.
fn sail_rt<D: DualNum<f64> + Copy>(nu: f64, x: [D; 4], ac: D, alpha: D) -> (D, D) {
    let phi = x[3] * OM - x[2] + (PI - nu);
    let n = phi + alpha;
    let mag = ac * alpha.cos() * alpha.cos();
    (mag * n.cos(), mag * n.sin())
}

/// `d[a, e, ω, t]/dν` of the steered sail by `rates_rt`.
fn sail_rates<D: DualNum<f64> + Copy>(d: Dynamics, nu: f64, x: [D; 4], ac: D, alpha: D) -> [D; 4] {
    let (ar, at) = sail_rt(nu, x, ac, alpha);
    rates_rt(d, nu, x, ar, at, MU)
}

/// `H = λ·f` of the steered sail.
fn sail_h<D: DualNum<f64> + Copy>(
    d: Dynamics,
    nu: f64,
    x: [D; 4],
    lam: &[f64; 4],
    ac: D,
    alpha: D,
) -> D {
    let f = sail_rates(d, nu, x, ac, alpha);
    f[0] * lam[0] + f[1] * lam[1] + f[2] * lam[2] + f[3] * lam[3]
}

fn seeded_dual(v: [f64; 6], k: usize) -> [Dual64; 6] {
    std::array::from_fn(|i| Dual64::new(v[i], if i == k { 1.0 } else { 0.0 }))
}

/// `J[k][v] = ∂f_k/∂var_v` for `var = [a, e, ω, t, a_c, α]`, by forward-mode AD.
fn ad_first(d: Dynamics, c: &Case) -> [[f64; 6]; 4] {
    let cols: [[f64; 4]; 6] = std::array::from_fn(|v| {
        let s = seeded_dual(c.vars(), v);
        sail_rates(d, c.nu, [s[0], s[1], s[2], s[3]], s[4], s[5]).map(|f| f.eps)
    });
    std::array::from_fn(|k| std::array::from_fn(|v| cols[v][k]))
}

/// `∂²f_k/∂α²`, by hyper-dual AD.
fn ad_dalpha2(d: Dynamics, c: &Case) -> [f64; 4] {
    let x = c.x.map(HyperDual64::from);
    let alpha = HyperDual64::new(c.alpha, 1.0, 1.0, 0.0);
    sail_rates(d, c.nu, x, HyperDual64::from(c.ac), alpha).map(|f| f.eps1eps2)
}

/// `∂f_k/∂a_r` and `∂f_k/∂a_t` at the thrust of `c`, by AD of `rates_rt`.
fn ad_thrust(d: Dynamics, c: &Case) -> [[f64; 4]; 2] {
    let (ar, at) = sail_rt(c.nu, c.x, c.ac, c.alpha);
    let x = c.x.map(Dual64::from);
    [
        rates_rt(d, c.nu, x, Dual64::new(ar, 1.0), Dual64::from(at), MU).map(|f| f.eps),
        rates_rt(d, c.nu, x, Dual64::from(ar), Dual64::new(at, 1.0), MU).map(|f| f.eps),
    ]
}

// --------------------------------------------------------------------- ad_*

fn ad_state_rhs(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let want = sail_rates::<f64>(v.dynamics, c.nu, c.x, c.ac, c.alpha);
    let got = (v.state_rhs)(c.nu, &c.x, c.ac, c.alpha, MU, OM);
    let floor = row_floor(&want);
    let mut worst = 0.0f64;
    for i in 0..4 {
        worst = worst.max(rel(
            &format!("state_rhs[{i}]"),
            got[i],
            want[i],
            floor,
            AD_RTOL,
        )?);
    }
    let (h, m) = lam_dot(&c.lam, |k| want[k]);
    let ham = (v.hamiltonian)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
    worst = worst.max(rel("hamiltonian", ham, h, m, AD_RTOL)?);
    Ok(worst)
}

fn ad_derivatives(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let j = ad_first(v.dynamics, c);
    let args = (c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
    let jac = (v.jac_x)(c.nu, &c.x, c.ac, c.alpha, MU, OM);
    let dfa = (v.df_dac)(c.nu, &c.x, c.ac, c.alpha, MU, OM);
    let cos = (v.costate_rhs)(args.0, args.1, args.2, args.3, args.4, args.5, args.6);
    let h1 = (v.h1)(args.0, args.1, args.2, args.3, args.4, args.5, args.6);
    let dha = (v.dh_dalpha)(args.0, args.1, args.2, args.3, args.4, args.5, args.6);
    let d2ha = (v.d2h_dalpha2)(args.0, args.1, args.2, args.3, args.4, args.5, args.6);
    let pr = (v.primer)(args.0, args.1, args.2, args.3, args.4, args.5, args.6);
    // Term magnitudes of the thrust derivatives through the chain rule,
    // `Σ_q |∂f_i/∂a_q| |∂a_q/∂v|` for `v = a_c, α` and `∂²/∂α²` (the last without the
    // `O(a_c²)` curvature of the exact form in the thrust): floors for entries that are
    // cancellations of larger terms (e.g. `∂(da/dν)/∂a_c` where `a_r e sin ν` and
    // `a_t p/r` nearly cancel), which both codes round at the level of those terms.
    let g = ad_thrust(v.dynamics, c);
    let psi = PI - c.nu + OM * c.x[3] - c.x[2] + c.alpha;
    let (sa, ca) = c.alpha.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let (s2, c2) = ((2.0 * ca * sa).abs(), (2.0 * (ca * ca - sa * sa)).abs());
    let terms = |da: [f64; 2]| -> [f64; 4] {
        std::array::from_fn(|i| (g[0][i] * da[0]).abs() + (g[1][i] * da[1]).abs())
    };
    let t_ac = terms([ca * ca * cp, ca * ca * sp]);
    let t_al = terms([
        c.ac * (s2 * cp.abs() + ca * ca * sp.abs()),
        c.ac * (s2 * sp.abs() + ca * ca * cp.abs()),
    ]);
    let t_al2 = terms([
        c.ac * ((c2 + ca * ca) * cp.abs() + 2.0 * s2 * sp.abs()),
        c.ac * ((c2 + ca * ca) * sp.abs() + 2.0 * s2 * cp.abs()),
    ]);
    let lam_abs = |t: [f64; 4]| (0..4).map(|i| (c.lam[i] * t[i]).abs()).sum::<f64>();
    let mut worst = 0.0f64;
    for i in 0..4 {
        let floor = row_floor(&j[i]);
        for k in 0..4 {
            let e = rel(
                &format!("jac_x[{i}][{k}]"),
                jac[i][k],
                j[i][k],
                floor,
                AD_RTOL,
            )?;
            worst = worst.max(e);
        }
        worst = worst.max(rel(
            &format!("df_dac[{i}]"),
            dfa[i],
            j[i][4],
            floor.max(t_ac[i]),
            AD_RTOL,
        )?);
    }
    for k in 0..4 {
        let (s, m) = lam_dot(&c.lam, |i| j[i][k]);
        worst = worst.max(rel(&format!("costate_rhs[{k}]"), cos[k], -s, m, AD_RTOL)?);
    }
    let (s, m) = lam_dot(&c.lam, |i| j[i][4]);
    worst = worst.max(rel("h1", h1, s, m.max(lam_abs(t_ac)), AD_RTOL)?);
    let (s, m) = lam_dot(&c.lam, |i| j[i][5]);
    worst = worst.max(rel("dh_dalpha", dha, s, m.max(lam_abs(t_al)), AD_RTOL)?);
    let t = ad_dalpha2(v.dynamics, c);
    let (s, m) = lam_dot(&c.lam, |i| t[i]);
    worst = worst.max(rel("d2h_dalpha2", d2ha, s, m.max(lam_abs(t_al2)), AD_RTOL)?);
    for (q, name) in ["primer[r]", "primer[t]"].iter().enumerate() {
        let (s, m) = lam_dot(&c.lam, |i| g[q][i]);
        worst = worst.max(rel(name, pr[q], s, m, AD_RTOL)?);
    }
    Ok(worst)
}

#[test]
fn ad_state_rhs_paper_matches_rates_rt() {
    run("ad_state_rhs_paper", |c| ad_state_rhs(&PAPER, c));
}

#[test]
fn ad_state_rhs_exact_matches_rates_rt() {
    run("ad_state_rhs_exact", |c| ad_state_rhs(&EXACT, c));
}

#[test]
fn ad_derivatives_paper() {
    run("ad_derivatives_paper", |c| ad_derivatives(&PAPER, c));
}

#[test]
fn ad_derivatives_exact() {
    run("ad_derivatives_exact", |c| ad_derivatives(&EXACT, c));
}

// ---------------------------------------------------------------------- fd_*

/// Central-difference steps for `[a, e, ω, t, a_c, α]` (`t` enters only through `Ω⊕ t`).
fn steps(c: &Case) -> [f64; 6] {
    [1e-4, 1e-4, 1e-4, 1e-4 / OM, 1e-3 * c.ac, 1e-4]
}

/// `∂g/∂var_v` by fourth-order central differences.
fn central<const N: usize>(c: &Case, v: usize, g: impl Fn(&Case) -> [f64; N]) -> [f64; N] {
    let h = steps(c)[v];
    crate::property::central4(h, |k| {
        let mut q = c.vars();
        q[v] += k * h;
        g(&c.with_vars(q))
    })
}

/// Compares `got[i] = ∂g_i/∂var_v` with central differences of `g`, with the rounding
/// allowance of `tests/costates`: `100 ε max(|g|, scale) / h`, or `1e-6 scale`.
fn fd_compare<const N: usize>(
    what: &str,
    c: &Case,
    v: usize,
    got: [f64; N],
    scale: [f64; N],
    g: impl Fn(&Case) -> [f64; N],
) -> Result<f64, TestCaseError> {
    let want = central(c, v, &g);
    let g0 = g(c);
    let h = steps(c)[v];
    let mut worst = 0.0f64;
    for i in 0..N {
        let noise = 100.0 * f64::EPSILON * g0[i].abs().max(scale[i]) / h;
        let floor = (noise / FD_RTOL).max(1e-6 * scale[i]);
        let e = rel(
            &format!("{what}[{i}] wrt var {v}"),
            got[i],
            want[i],
            floor,
            FD_RTOL,
        )?;
        worst = worst.max(e);
    }
    Ok(worst)
}

fn fd_derivatives(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let jac = (v.jac_x)(c.nu, &c.x, c.ac, c.alpha, MU, OM);
    let dfa = (v.df_dac)(c.nu, &c.x, c.ac, c.alpha, MU, OM);
    let cos = (v.costate_rhs)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
    let h1 = (v.h1)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
    let dha = (v.dh_dalpha)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
    let d2ha = (v.d2h_dalpha2)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
    let f = |q: &Case| (v.state_rhs)(q.nu, &q.x, q.ac, q.alpha, MU, OM);
    let ham = |q: &Case| [(v.hamiltonian)(q.nu, &q.x, &q.lam, q.ac, q.alpha, MU, OM)];
    let dh = |q: &Case| [(v.dh_dalpha)(q.nu, &q.x, &q.lam, q.ac, q.alpha, MU, OM)];
    let f0 = f(c);
    let hscale = [lam_dot(&c.lam, |k| f0[k]).1];
    // Scale of ∂H/∂α: the thrust part of H, `a_c Σ|λ_k ∂f_k/∂a_c|`, times 3 (∂n̂/∂α and
    // ∂cos²α/∂α are of order one and two).
    let dscale = [3.0 * c.ac * lam_dot(&c.lam, |k| dfa[k]).1];
    let mut worst = 0.0f64;
    for j in 0..4 {
        let col = std::array::from_fn(|i| jac[i][j]);
        worst = worst.max(fd_compare("jac_x", c, j, col, f0.map(f64::abs), f)?);
        worst = worst.max(fd_compare("costate_rhs", c, j, [-cos[j]], hscale, ham)?);
    }
    worst = worst.max(fd_compare("df_dac", c, 4, dfa, f0.map(f64::abs), f)?);
    worst = worst.max(fd_compare("h1", c, 4, [h1], hscale, ham)?);
    worst = worst.max(fd_compare("dh_dalpha", c, 5, [dha], hscale, ham)?);
    worst = worst.max(fd_compare("d2h_dalpha2", c, 5, [d2ha], dscale, dh)?);
    Ok(worst)
}

#[test]
fn fd_derivatives_paper() {
    run("fd_derivatives_paper", |c| fd_derivatives(&PAPER, c));
}

#[test]
fn fd_derivatives_exact() {
    run("fd_derivatives_exact", |c| fd_derivatives(&EXACT, c));
}

// ------------------------------------------------------------------ analytic_*

/// The work fraction `cos²α cos(α̃ − α)`, generic so that its `α`-derivative is AD.
fn work<D: DualNum<f64> + Copy>(alpha_tilde: f64, alpha: D) -> D {
    alpha.cos() * alpha.cos() * (-alpha + alpha_tilde).cos()
}

/// Brute-force maximiser of a smooth `g` over `[−π/2, π/2]`: the best of a fine grid,
/// then bisection on the sign of `g'` in the bracket of its neighbours. (Golden-section
/// search on values cannot resolve a smooth maximum below `√ε ≈ 1e-8` rad, so the
/// refinement uses the derivative's sign, which is resolved to a few ulps.)
fn brute_force_argmax(g: impl Fn(f64) -> f64, dg: impl Fn(f64) -> f64) -> f64 {
    const N: usize = 4000;
    let h = PI / N as f64;
    let grid = |i: usize| -FRAC_PI_2 + h * i as f64;
    let best = (0..=N)
        .max_by(|&i, &j| g(grid(i)).total_cmp(&g(grid(j))))
        .map_or(0.0, grid);
    let (mut lo, mut hi) = ((best - h).max(-FRAC_PI_2), (best + h).min(FRAC_PI_2));
    if dg(lo) <= 0.0 {
        return lo;
    }
    if dg(hi) >= 0.0 {
        return hi;
    }
    while hi - lo > 1e-15 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if dg(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn brute_force_cone_angle(alpha_tilde: f64) -> f64 {
    brute_force_argmax(
        |al| work(alpha_tilde, al),
        |al| work(alpha_tilde, Dual64::new(al, 1.0)).eps,
    )
}

/// The law against brute force for one `α̃`; returns the angle error.
fn cone_angle_case(alpha_tilde: f64) -> Result<f64, TestCaseError> {
    let got = locally_optimal_cone_angle(alpha_tilde);
    let want = brute_force_cone_angle(alpha_tilde);
    let err = (got - want).abs();
    prop_assert!(
        err <= ALPHA_TOL,
        "α̃ = {alpha_tilde}: law {got}, brute force {want}, error {err:e}"
    );
    prop_assert!(
        got.abs() <= FRAC_PI_2 && got * alpha_tilde >= 0.0 && got.abs() < alpha_tilde.abs()
            || got == 0.0
    );
    // The attained work is positive and the best of the grid.
    let best = sail_work_fraction(alpha_tilde, got);
    prop_assert!(best > 0.0, "α̃ = {alpha_tilde}: max work {best:e} ≤ 0");
    prop_assert!(best >= sail_work_fraction(alpha_tilde, want) - 4.0 * f64::EPSILON);
    prop_assert_eq!(locally_optimal_cone_angle(-alpha_tilde), -got);
    Ok(err)
}

#[test]
fn analytic_cone_angle_matches_brute_force() {
    let lim = PI - 1e-9;
    run_with("analytic_cone_angle", -lim..=lim, |&at| cone_angle_case(at));
    let mut worst = 0.0f64;
    for at in [
        1e-300,
        1e-12,
        1e-6,
        0.1,
        FRAC_PI_2,
        3.0,
        PI - 1e-3,
        PI - 1e-6,
    ] {
        for s in [1.0, -1.0] {
            worst = worst.max(cone_angle_case(s * at).unwrap_or_else(|e| panic!("{e}")));
        }
    }
    eprintln!("analytic_cone_angle edge values: max error {worst:.3e}");
}

/// `α̃ = 0`: Sun-pointing; `α̃ = π/2`: `tan α = 1/√2`; `α̃ = π` (primer exactly
/// sunward): feathered `α = π/2`, no attitude does positive work, the maximum is 0.
#[test]
fn analytic_cone_angle_special_values() {
    assert_eq!(locally_optimal_cone_angle(0.0), 0.0);
    let a = locally_optimal_cone_angle(FRAC_PI_2);
    assert!((a.tan() - 0.5f64.sqrt()).abs() < 1e-15, "α(π/2) = {a}");
    assert_eq!(locally_optimal_cone_angle(PI), FRAC_PI_2);
    assert_eq!(locally_optimal_cone_angle(-PI), -FRAC_PI_2);
    assert!(sail_work_fraction(PI, FRAC_PI_2).abs() < 1e-32);
    for i in 1..1000 {
        let al = -FRAC_PI_2 + PI * i as f64 / 1000.0;
        assert!(sail_work_fraction(PI, al) < 0.0, "work at α = {al} ≥ 0");
    }
    // Continuity towards the feathered limit: α → π/2 − 2δ/3 as α̃ = π − δ.
    for delta in [1e-3, 1e-6, 1e-9] {
        let a = locally_optimal_cone_angle(PI - delta);
        assert!(
            (FRAC_PI_2 - a - 2.0 * delta / 3.0).abs() < delta * delta + 4.0 * f64::EPSILON,
            "δ = {delta}: α = {a}"
        );
    }
}

/// `α = 0` reproduces the Sun-pointing model with `A = a_c`: `sail_components` against
/// `sun_pointing_components`, the generated steered rates against `model::rates`, and
/// the generated steered costates and `h1` against `ocp::generated` (SPSD).
#[test]
fn analytic_alpha_zero_reproduces_spsd_rates() {
    const TOL: f64 = 1e-12;
    run("analytic_alpha_zero", |c| {
        let mut worst = 0.0f64;
        let (ar, at) = sail_components(c.nu, c.x[2], c.x[3], c.ac, 0.0, OM);
        let (ar0, at0) = sun_pointing_components(c.nu, c.x[2], c.x[3], c.ac, OM);
        worst = worst.max(rel("a_r", ar, ar0, 1e-3 * c.ac, TOL)?);
        worst = worst.max(rel("a_t", at, at0, 1e-3 * c.ac, TOL)?);
        // The library components against the hand-written ones at the case's α.
        let (ar, at) = sail_components(c.nu, c.x[2], c.x[3], c.ac, c.alpha, OM);
        let (ar1, at1) = sail_rt(c.nu, c.x, c.ac, c.alpha);
        let mag = c.ac * c.alpha.cos().powi(2);
        worst = worst.max(rel("a_r(α)", ar, ar1, 1e-3 * mag, TOL)?);
        worst = worst.max(rel("a_t(α)", at, at1, 1e-3 * mag, TOL)?);
        for (v, cos_spsd, h1_spsd) in [
            (
                &PAPER,
                generated::paper::costate_rhs as LamVec4FnSpsd,
                generated::paper::h1 as LamScalarFnSpsd,
            ),
            (&EXACT, generated::exact::costate_rhs, generated::exact::h1),
        ] {
            let want = rates::<f64>(v.dynamics, c.nu, c.x, c.ac, MU, OM);
            let got = (v.state_rhs)(c.nu, &c.x, c.ac, 0.0, MU, OM);
            let floor = row_floor(&want);
            for i in 0..4 {
                worst = worst.max(rel(
                    &format!("state_rhs[{i}]"),
                    got[i],
                    want[i],
                    floor,
                    TOL,
                )?);
            }
            let got = (v.costate_rhs)(c.nu, &c.x, &c.lam, c.ac, 0.0, MU, OM);
            let want = cos_spsd(c.nu, &c.x, &c.lam, c.ac, MU, OM);
            // Floors: the magnitudes `Σ_k |λ_k ∂f_k/∂x_i|` of the terms of −∂H/∂x_i.
            let jac = (v.jac_x)(c.nu, &c.x, c.ac, 0.0, MU, OM);
            for i in 0..4 {
                let (_, m) = lam_dot(&c.lam, |k| jac[k][i]);
                worst = worst.max(rel(&format!("costate_rhs[{i}]"), got[i], want[i], m, TOL)?);
            }
            let got = (v.h1)(c.nu, &c.x, &c.lam, c.ac, 0.0, MU, OM);
            let want = h1_spsd(c.nu, &c.x, &c.lam, c.ac, MU, OM);
            let (_, m) = lam_dot(&c.lam, |k| (v.df_dac)(c.nu, &c.x, c.ac, 0.0, MU, OM)[k]);
            worst = worst.max(rel("h1", got, want, m, TOL)?);
        }
        Ok(worst)
    });
}

type LamVec4FnSpsd = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64) -> [f64; 4];
type LamScalarFnSpsd = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64) -> f64;

/// The primer through the chain rule: with `a = a_c cos²α (cos ψ, sin ψ)`, `ψ = φ + α`,
/// `h1 = p·a/a_c` and `∂H/∂α = p·a_c(−2 cos α sin α (cos ψ, sin ψ) + cos²α (−sin ψ, cos ψ))`.
#[test]
fn analytic_primer_chain_rule() {
    const TOL: f64 = 1e-11;
    run("analytic_primer_chain_rule", |c| {
        let mut worst = 0.0f64;
        let psi = PI - c.nu + OM * c.x[3] - c.x[2] + c.alpha;
        let (sa, ca) = c.alpha.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let da_dac = [ca * ca * cp, ca * ca * sp];
        let da_dalpha = [
            c.ac * (-2.0 * ca * sa * cp - ca * ca * sp),
            c.ac * (-2.0 * ca * sa * sp + ca * ca * cp),
        ];
        for v in [&PAPER, &EXACT] {
            let p = (v.primer)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
            let h1 = (v.h1)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
            let dha = (v.dh_dalpha)(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
            let pm = p[0].abs().max(p[1].abs());
            worst = worst.max(rel(
                "h1",
                p[0] * da_dac[0] + p[1] * da_dac[1],
                h1,
                pm * ca * ca,
                TOL,
            )?);
            let want = p[0] * da_dalpha[0] + p[1] * da_dalpha[1];
            worst = worst.max(rel("dh_dalpha", dha, want, pm * c.ac * ca, TOL)?);
        }
        // The paper primer does not depend on the thrust.
        let p0 = paper::primer(c.nu, &c.x, &c.lam, 0.0, 0.0, MU, OM);
        let p1 = paper::primer(c.nu, &c.x, &c.lam, c.ac, c.alpha, MU, OM);
        prop_assert_eq!(p0, p1);
        Ok(worst)
    });
}

// ------------------------------------------------------------- optimal alpha

/// Work counts and near-degenerate cases seen by [`optimal_alpha_case`].
#[derive(Default)]
struct AlphaStats {
    newton: Cell<u32>,
    degenerate: Cell<u32>,
}

/// `optimal_alpha` against brute-force maximisation of the hand-written `H(α)`, refined
/// on the sign of its AD derivative, to `ALPHA_TOL`.
///
/// When the primer points almost exactly sunward the maximum sits within `~1e-3` rad of
/// a feathered end `±π/2` and gains only `~1e-13` over zero thrust, below the rounding
/// of `H` on the grid, so the grid may pick the wrong end. Such a case passes only if
/// `optimal_alpha` does at least as well as the brute force (up to the rounding of `H`)
/// and is a stationary point of `H` by AD; these cases are counted and printed.
fn optimal_alpha_case(d: Dynamics, c: &Case, stats: &AlphaStats) -> Result<f64, TestCaseError> {
    let got = optimal_alpha(d, c.nu, &c.x, &c.lam, c.ac, MU, OM);
    let counted = optimal_alpha_counted(d, c.nu, &c.x, &c.lam, c.ac, MU, OM);
    prop_assert_eq!(got, counted.alpha);
    stats
        .newton
        .set(stats.newton.get().max(counted.newton_iterations));
    let xd = c.x.map(Dual64::from);
    let h = |al: f64| sail_h(d, c.nu, c.x, &c.lam, c.ac, al);
    let dh = |al: f64| {
        sail_h(
            d,
            c.nu,
            xd,
            &c.lam,
            Dual64::from(c.ac),
            Dual64::new(al, 1.0),
        )
        .eps
    };
    let want = brute_force_argmax(h, dh);
    let err = (got - want).abs();
    // Rounding of H: a few tens of ulps of its largest terms `|λ_k f_k|`.
    let f = sail_rates::<f64>(d, c.nu, c.x, c.ac, want);
    let rounding = 32.0 * f64::EPSILON * lam_dot(&c.lam, |k| f[k]).1;
    prop_assert!(
        h(got) >= h(want) - rounding,
        "{d:?}: H(optimal_alpha = {got}) = {:e} < H(brute force = {want}) = {:e}",
        h(got),
        h(want)
    );
    if err > ALPHA_TOL {
        // Scale of ∂H/∂α: the thrust part of H at full thrust (α = 0; see
        // `fd_derivatives`).
        let dfa = (if d == Dynamics::Paper {
            PAPER.df_dac
        } else {
            EXACT.df_dac
        })(c.nu, &c.x, c.ac, 0.0, MU, OM);
        let dscale = 3.0 * c.ac * lam_dot(&c.lam, |k| dfa[k]).1;
        prop_assert!(
            dh(got).abs() <= 1e-10 * dscale,
            "{d:?}: optimal_alpha {got}, brute force {want}, error {err:e}; H {:e} vs {:e}",
            h(got),
            h(want)
        );
        stats.degenerate.set(stats.degenerate.get() + 1);
        return Ok(0.0);
    }
    if d == Dynamics::Paper {
        let p = paper::primer(c.nu, &c.x, &c.lam, c.ac, 0.0, MU, OM);
        let at = primer_angle_from_sun_line(c.nu, &c.x, p, OM).unwrap_or(0.0);
        prop_assert_eq!(got, locally_optimal_cone_angle(at));
    }
    Ok(err)
}

#[test]
fn ad_optimal_alpha_paper_matches_brute_force() {
    let stats = AlphaStats::default();
    run("ad_optimal_alpha_paper", |c| {
        optimal_alpha_case(Dynamics::Paper, c, &stats)
    });
    eprintln!(
        "ad_optimal_alpha_paper: {} near-feathered cases resolved by H, not the grid",
        stats.degenerate.get()
    );
}

#[test]
fn ad_optimal_alpha_exact_matches_brute_force() {
    let stats = AlphaStats::default();
    run("ad_optimal_alpha_exact", |c| {
        optimal_alpha_case(Dynamics::Exact, c, &stats)
    });
    eprintln!(
        "ad_optimal_alpha_exact: max Newton iterations {}, {} near-feathered cases resolved \
         by H, not the grid",
        stats.newton.get(),
        stats.degenerate.get()
    );
}
