//! `smartdust::ocp::generated` (written by `tools/derive_costates.py`) checked by machine:
//! every generated function against num-dual automatic differentiation of the
//! hand-written `smartdust::model::rates` (`ad_*`), against central differences of the
//! generated lower-order functions (`fd_*`), and at one fixed state against values worked
//! out by hand (`analytic_*`, which catches a dropped parenthesis deterministically).
//!
//! States are random and physically meaningful (proptest), in units `L = a0`,
//! `T = sqrt(a0³/μ)`: `a ∈ [0.7, 1.3]`, `e ∈ [0.05, 0.8]`, `ω ∈ [−0.5, 0.5]`,
//! `t ∈ [0, 7]`, `ν ∈ [0, 2π]`, `λ_i ∈ [−10, 10]`, `A ∈ [1e-4, 5e-3]`, `μ = 1`,
//! `Ω⊕ = 0.0113`.

use num_dual::{Dual64, HyperDual64};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use smartdust::model::{rates, Dynamics};
use smartdust::ocp::generated::{exact, paper};

const MU: f64 = 1.0;
const OM: f64 = 0.0113;
/// Relative tolerance against automatic differentiation.
const AD_RTOL: f64 = 1e-10;
/// Relative tolerance against central differences (sixth order, Richardson). Not the
/// 1e-10 of AD: at some states the functions are sums of terms that nearly cancel, and
/// the rounding of those terms (not of the result) over the step reaches a few 1e-8 of
/// the derivative (largest seen over 6000 random states: 4.9e-8). The AD comparison is
/// the 1e-10 check; this one is independent of num-dual and of the hand-written rates.
const FD_RTOL: f64 = 2e-7;
const CASES: u32 = 512;

type Vec4Fn = fn(f64, &[f64; 4], f64, f64, f64) -> [f64; 4];
type Mat4Fn = fn(f64, &[f64; 4], f64, f64, f64) -> [[f64; 4]; 4];
type LamVec4Fn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64) -> [f64; 4];
type LamMat4Fn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64) -> [[f64; 4]; 4];
type LamScalarFn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64) -> f64;

/// One dynamics variant: the hand-written model and its generated derivatives.
struct Variant {
    dynamics: Dynamics,
    state_rhs: Vec4Fn,
    jac_x: Mat4Fn,
    df_damag: Vec4Fn,
    costate_rhs: LamVec4Fn,
    h1: LamScalarFn,
    dcostate_dx: LamMat4Fn,
    dcostate_damag: LamVec4Fn,
    dh1_dx: LamVec4Fn,
    dh1_damag: LamScalarFn,
}

const PAPER: Variant = Variant {
    dynamics: Dynamics::Paper,
    state_rhs: paper::state_rhs,
    jac_x: paper::jac_x,
    df_damag: paper::df_damag,
    costate_rhs: paper::costate_rhs,
    h1: paper::h1,
    dcostate_dx: paper::dcostate_dx,
    dcostate_damag: paper::dcostate_damag,
    dh1_dx: paper::dh1_dx,
    dh1_damag: paper::dh1_damag,
};

const EXACT: Variant = Variant {
    dynamics: Dynamics::Exact,
    state_rhs: exact::state_rhs,
    jac_x: exact::jac_x,
    df_damag: exact::df_damag,
    costate_rhs: exact::costate_rhs,
    h1: exact::h1,
    dcostate_dx: exact::dcostate_dx,
    dcostate_damag: exact::dcostate_damag,
    dh1_dx: exact::dh1_dx,
    dh1_damag: exact::dh1_damag,
};

#[derive(Debug, Clone, Copy)]
struct Case {
    nu: f64,
    x: [f64; 4],
    lam: [f64; 4],
    amag: f64,
}

impl Case {
    /// The five differentiation variables `[a, e, ω, t, A]`.
    fn vars(&self) -> [f64; 5] {
        [self.x[0], self.x[1], self.x[2], self.x[3], self.amag]
    }

    fn with_vars(&self, v: [f64; 5]) -> Case {
        Case {
            x: [v[0], v[1], v[2], v[3]],
            amag: v[4],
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
    )
        .prop_map(|(nu, (a, e, w, t), (la, le, lw, lt), amag)| Case {
            nu,
            x: [a, e, w, t],
            lam: [la, le, lw, lt],
            amag,
        })
}

/// Runs `check` on the random cases and prints the largest error it reported.
fn run(name: &str, check: impl Fn(&Case) -> Result<f64, TestCaseError>) {
    crate::property::run_fixed_seed(name, CASES, cases(), check);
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

// ------------------------------------------------------------------ AD references

fn seeded_dual(v: [f64; 5], k: usize) -> [Dual64; 5] {
    std::array::from_fn(|i| Dual64::new(v[i], if i == k { 1.0 } else { 0.0 }))
}

/// `J[k][v] = ∂f_k/∂var_v` for `var = [a, e, ω, t, A]`, by forward-mode AD of `rates`.
fn ad_first(d: Dynamics, c: &Case) -> [[f64; 5]; 4] {
    let cols: [[f64; 4]; 5] = std::array::from_fn(|v| {
        let s = seeded_dual(c.vars(), v);
        rates(d, c.nu, [s[0], s[1], s[2], s[3]], s[4], MU, OM).map(|f| f.eps)
    });
    std::array::from_fn(|k| std::array::from_fn(|v| cols[v][k]))
}

/// `T[k][u][v] = ∂²f_k/∂var_u∂var_v`, by hyper-dual AD of `rates`.
fn ad_second(d: Dynamics, c: &Case) -> [[[f64; 5]; 5]; 4] {
    let vars = c.vars();
    let t_uv: [[[f64; 4]; 5]; 5] = std::array::from_fn(|u| {
        std::array::from_fn(|v| {
            let s: [HyperDual64; 5] = std::array::from_fn(|i| {
                HyperDual64::new(
                    vars[i],
                    if i == u { 1.0 } else { 0.0 },
                    if i == v { 1.0 } else { 0.0 },
                    0.0,
                )
            });
            rates(d, c.nu, [s[0], s[1], s[2], s[3]], s[4], MU, OM).map(|f| f.eps1eps2)
        })
    });
    std::array::from_fn(|k| std::array::from_fn(|u| std::array::from_fn(|v| t_uv[u][v][k])))
}

/// `Σ_k λ_k g_k` and the magnitude of its terms `Σ_k |λ_k g_k|` (the floor for a
/// relative error when the sum cancels).
fn lam_dot(lam: &[f64; 4], g: impl Fn(usize) -> f64) -> (f64, f64) {
    (0..4).fold((0.0, 0.0), |(s, m), k| {
        let term = lam[k] * g(k);
        (s + term, m + term.abs())
    })
}

/// Floor for entries that are single derivatives (no λ-sum): `1e-4` of the largest
/// entry of the same row, i.e. an absolute allowance of `1e-14 ≈ 45 ε` times the row
/// maximum. An entry much smaller than its row is a cancellation of larger terms, and
/// both codes round at the level of those terms.
fn row_floor(row: &[f64]) -> f64 {
    1e-4 * row.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn ad_state_rhs(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let want = rates::<f64>(v.dynamics, c.nu, c.x, c.amag, MU, OM);
    let got = (v.state_rhs)(c.nu, &c.x, c.amag, MU, OM);
    // `da/dν` can cancel to zero; the floor is a tiny fraction of the largest rate.
    let floor = row_floor(&want);
    let mut worst = 0.0f64;
    for i in 0..4 {
        let e = rel(&format!("state_rhs[{i}]"), got[i], want[i], floor, AD_RTOL)?;
        worst = worst.max(e);
    }
    Ok(worst)
}

fn ad_first_order(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let j = ad_first(v.dynamics, c);
    let jac = (v.jac_x)(c.nu, &c.x, c.amag, MU, OM);
    let dfa = (v.df_damag)(c.nu, &c.x, c.amag, MU, OM);
    let cos = (v.costate_rhs)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let h1 = (v.h1)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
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
        let e = rel(&format!("df_damag[{i}]"), dfa[i], j[i][4], floor, AD_RTOL)?;
        worst = worst.max(e);
    }
    for k in 0..4 {
        let (s, m) = lam_dot(&c.lam, |i| j[i][k]);
        let e = rel(&format!("costate_rhs[{k}]"), cos[k], -s, m, AD_RTOL)?;
        worst = worst.max(e);
    }
    let (s, m) = lam_dot(&c.lam, |i| j[i][4]);
    worst = worst.max(rel("h1", h1, s, m, AD_RTOL)?);
    Ok(worst)
}

fn ad_second_order(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let t = ad_second(v.dynamics, c);
    let dcx = (v.dcostate_dx)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let dca = (v.dcostate_damag)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let dhx = (v.dh1_dx)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let dha = (v.dh1_damag)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let mut worst = 0.0f64;
    // The scale of a whole Hessian row of H; `1e-4` of it is a floor for entries that
    // vanish by cancellation (as in `row_floor`).
    let row_scale = |u: usize| {
        (0..5)
            .map(|w| lam_dot(&c.lam, |k| t[k][u][w]).1)
            .fold(0.0f64, f64::max)
    };
    for i in 0..4 {
        let rs = 1e-4 * row_scale(i);
        for jj in 0..4 {
            let (s, m) = lam_dot(&c.lam, |k| t[k][i][jj]);
            let e = rel(
                &format!("dcostate_dx[{i}][{jj}]"),
                dcx[i][jj],
                -s,
                m.max(rs),
                AD_RTOL,
            )?;
            worst = worst.max(e);
        }
        let (s, m) = lam_dot(&c.lam, |k| t[k][i][4]);
        let e = rel(
            &format!("dcostate_damag[{i}]"),
            dca[i],
            -s,
            m.max(rs),
            AD_RTOL,
        )?;
        worst = worst.max(e);
    }
    let rs = 1e-4 * row_scale(4);
    for jj in 0..4 {
        let (s, m) = lam_dot(&c.lam, |k| t[k][4][jj]);
        let e = rel(&format!("dh1_dx[{jj}]"), dhx[jj], s, m.max(rs), AD_RTOL)?;
        worst = worst.max(e);
    }
    let (s, m) = lam_dot(&c.lam, |k| t[k][4][4]);
    // `dh1_damag` vanishes identically for the paper form (f is linear in A).
    worst = worst.max(rel("dh1_damag", dha, s, m.max(rs).max(1e-300), AD_RTOL)?);
    Ok(worst)
}

#[test]
fn ad_state_rhs_paper_matches_gauss_rates() {
    run("ad_state_rhs_paper", |c| ad_state_rhs(&PAPER, c));
}

#[test]
fn ad_state_rhs_exact_matches_gauss_rates() {
    run("ad_state_rhs_exact", |c| ad_state_rhs(&EXACT, c));
}

#[test]
fn ad_first_order_paper() {
    run("ad_first_order_paper", |c| ad_first_order(&PAPER, c));
}

#[test]
fn ad_first_order_exact() {
    run("ad_first_order_exact", |c| ad_first_order(&EXACT, c));
}

#[test]
fn ad_second_order_paper() {
    run("ad_second_order_paper", |c| ad_second_order(&PAPER, c));
}

#[test]
fn ad_second_order_exact() {
    run("ad_second_order_exact", |c| ad_second_order(&EXACT, c));
}

// ---------------------------------------------------------- central differences

/// Central-difference steps for `[a, e, ω, t, A]`; `t` enters only through `Ω⊕ t`, so
/// its step is that of `ω` divided by `Ω⊕`.
fn steps(c: &Case) -> [f64; 5] {
    [1e-3, 1e-3, 1e-3, 1e-3 / OM, 1e-2 * c.amag]
}

/// `∂g/∂var_v` by fourth-order central differences,
/// `D(h) = (−g(+2h) + 8 g(+h) − 8 g(−h) + g(−2h)) / 12h`, Richardson-extrapolated to sixth
/// order, `(16 D(h/2) − D(h)) / 15`, so that the truncation error stays far below the
/// 1e-10 tolerance. (Second order is not enough even for 1e-6: for small `e` and large `A`
/// the exact form is strongly nonlinear in `A`, because `dt/dν = 1/(h/r² − ω̇)` with
/// `ω̇ ∝ A/e`.)
fn central<const N: usize>(c: &Case, v: usize, g: impl Fn(&Case) -> [f64; N]) -> [f64; N] {
    let d = |h: f64| -> [f64; N] {
        crate::property::central4(h, |k| {
            let mut q = c.vars();
            q[v] += k * h;
            g(&c.with_vars(q))
        })
    };
    let h = steps(c)[v];
    let (coarse, fine) = (d(h), d(0.5 * h));
    std::array::from_fn(|i| (16.0 * fine[i] - coarse[i]) / 15.0)
}

/// Compares `got[i] = ∂g_i/∂var_v` with central differences of `g`. The absolute
/// allowance is the rounding noise of the difference quotient, `100 ε max(|g|, scale) / h`
/// (so the floor is that divided by the relative tolerance), or `1e-12 scale`.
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
        let floor = (noise / FD_RTOL).max(1e-12 * scale[i]);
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

fn fd_first_order(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let jac = (v.jac_x)(c.nu, &c.x, c.amag, MU, OM);
    let dfa = (v.df_damag)(c.nu, &c.x, c.amag, MU, OM);
    let cos = (v.costate_rhs)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let h1 = (v.h1)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let f = |q: &Case| (v.state_rhs)(q.nu, &q.x, q.amag, MU, OM);
    // H and the magnitude of its terms.
    let ham = |q: &Case| {
        let f = f(q);
        [lam_dot(&q.lam, |k| f[k]).0]
    };
    let f0 = f(c);
    let hscale = [lam_dot(&c.lam, |k| f0[k]).1];
    let mut worst = 0.0f64;
    for j in 0..4 {
        let col = std::array::from_fn(|i| jac[i][j]);
        worst = worst.max(fd_compare("jac_x", c, j, col, f0.map(f64::abs), f)?);
        worst = worst.max(fd_compare("costate_rhs", c, j, [-cos[j]], hscale, ham)?);
    }
    worst = worst.max(fd_compare("df_damag", c, 4, dfa, f0.map(f64::abs), f)?);
    worst = worst.max(fd_compare("h1", c, 4, [h1], hscale, ham)?);
    Ok(worst)
}

fn fd_second_order(v: &Variant, c: &Case) -> Result<f64, TestCaseError> {
    let dcx = (v.dcostate_dx)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let dca = (v.dcostate_damag)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let dhx = (v.dh1_dx)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let dha = (v.dh1_damag)(c.nu, &c.x, &c.lam, c.amag, MU, OM);
    let cos = |q: &Case| (v.costate_rhs)(q.nu, &q.x, &q.lam, q.amag, MU, OM);
    let h1 = |q: &Case| [(v.h1)(q.nu, &q.x, &q.lam, q.amag, MU, OM)];
    // Term magnitudes of −∂H/∂x and h1, from the generated first-order pieces.
    let jac = (v.jac_x)(c.nu, &c.x, c.amag, MU, OM);
    let dfa = (v.df_damag)(c.nu, &c.x, c.amag, MU, OM);
    let cscale: [f64; 4] = std::array::from_fn(|j| lam_dot(&c.lam, |k| jac[k][j]).1);
    let hscale = [lam_dot(&c.lam, |k| dfa[k]).1];
    let mut worst = 0.0f64;
    for j in 0..4 {
        let col = std::array::from_fn(|i| dcx[i][j]);
        worst = worst.max(fd_compare("dcostate_dx", c, j, col, cscale, cos)?);
        worst = worst.max(fd_compare("dh1_dx", c, j, [dhx[j]], hscale, h1)?);
    }
    worst = worst.max(fd_compare("dcostate_damag", c, 4, dca, cscale, cos)?);
    worst = worst.max(fd_compare("dh1_damag", c, 4, [dha], hscale, h1)?);
    Ok(worst)
}

#[test]
fn fd_first_order_paper() {
    run("fd_first_order_paper", |c| fd_first_order(&PAPER, c));
}

#[test]
fn fd_first_order_exact() {
    run("fd_first_order_exact", |c| fd_first_order(&EXACT, c));
}

#[test]
fn fd_second_order_paper() {
    run("fd_second_order_paper", |c| fd_second_order(&PAPER, c));
}

#[test]
fn fd_second_order_exact() {
    run("fd_second_order_exact", |c| fd_second_order(&EXACT, c));
}

// ------------------------------------------------------------- values by hand

/// At `a = 1, e = 1/2, ω = t = 0, ν = π/2, Ω⊕ = 0, μ = 1`: `θ = π/2`, so `a_r = 0`,
/// `a_t = A`, `sin ν = 1`, `cos ν = 0`, `p = r = 3/4`, `h = √(3/4)`, `r² = 9/16`.
/// Eqs (1)–(4) give `da = 3A/2`, `de = 9A/32`, `dω = 9A/4`, `dt = (r²/h)(1 + 9A/4)`;
/// the exact form gives `ȧ = 2A/h`, `ė = 3A/(8h)`, `ω̇ = 3A/h`, `dt/dν = 1/(h/r² − ω̇)`.
/// With `λ = [1, 2, 3, 4]`: `∂θ/∂ω = 1` gives `∂a_r/∂ω = A`, `∂a_t/∂ω = 0`, hence
/// paper `−∂H/∂ω = −(3A/4 + 2·9A/16) = −15A/8`, exact `−∂H/∂ω = −(A/h + 2·3A/(4h)) dt/dν`.
#[test]
fn analytic_fixed_state_hand_values() {
    let amag = 1e-3;
    let nu = std::f64::consts::FRAC_PI_2;
    let x = [1.0, 0.5, 0.0, 0.0];
    let lam = [1.0, 2.0, 3.0, 4.0];
    let h = 0.75f64.sqrt();
    let r2 = 9.0 / 16.0;
    let close = |what: &str, got: f64, want: f64| {
        assert!(
            (got - want).abs() <= 1e-13 * want.abs(),
            "{what}: got {got:e}, want {want:e}"
        );
    };

    let f = paper::state_rhs(nu, &x, amag, 1.0, 0.0);
    let want = [
        1.5 * amag,
        9.0 / 32.0 * amag,
        2.25 * amag,
        r2 / h * (1.0 + 2.25 * amag),
    ];
    for i in 0..4 {
        close(&format!("paper state_rhs[{i}]"), f[i], want[i]);
    }
    let h1 = paper::h1(nu, &x, &lam, amag, 1.0, 0.0);
    close(
        "paper h1",
        h1,
        1.5 + 2.0 * 9.0 / 32.0 + 3.0 * 2.25 + 4.0 * 2.25 * r2 / h,
    );
    let cos = paper::costate_rhs(nu, &x, &lam, amag, 1.0, 0.0);
    close("paper costate_rhs[2]", cos[2], -15.0 / 8.0 * amag);

    let dtdnu = 1.0 / (h / r2 - 3.0 * amag / h);
    let f = exact::state_rhs(nu, &x, amag, 1.0, 0.0);
    let want = [2.0 * amag / h, 0.375 * amag / h, 3.0 * amag / h, 1.0].map(|v| v * dtdnu);
    for i in 0..4 {
        close(&format!("exact state_rhs[{i}]"), f[i], want[i]);
    }
    let cos = exact::costate_rhs(nu, &x, &lam, amag, 1.0, 0.0);
    close("exact costate_rhs[2]", cos[2], -2.5 * amag / h * dtdnu);
}
