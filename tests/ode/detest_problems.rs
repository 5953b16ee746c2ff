//! The non-stiff DETEST problems (Hull, Enright, Fellen & Sedgwick, "Comparing numerical
//! methods for ordinary differential equations", SIAM J. Numer. Anal. 9, 1972), classes
//! A–E, five each, all on `t ∈ [0, 20]`. Shared by `tests/ode/detest.rs` and
//! `benches/detest.rs`.

use smartdust::ode::{solve_dense, Adams, OdeError, OdeSystem, Options, Stepper};

/// One DETEST problem: `y' = f(t, y)`, `y(0) = y0`, integrated to `t_end`.
pub struct Problem {
    pub name: &'static str,
    pub y0: Vec<f64>,
    pub t_end: f64,
    f: fn(f64, &[f64], &mut [f64]),
}

impl OdeSystem for Problem {
    fn dim(&self) -> usize {
        self.y0.len()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy)
    }
}

fn p(name: &'static str, y0: Vec<f64>, f: fn(f64, &[f64], &mut [f64])) -> Problem {
    Problem {
        name,
        y0,
        t_end: 20.0,
        f,
    }
}

/// Kepler orbit of eccentricity `e` (class D), periapsis on +x.
fn kepler_y0(e: f64) -> Vec<f64> {
    vec![1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()]
}

fn kepler(_t: f64, y: &[f64], dy: &mut [f64]) {
    let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = -y[0] / r3;
    dy[3] = -y[1] / r3;
}

/// C5: five outer planets about the Sun, heliocentric, `k² = 2.95912208286`.
fn five_body(_t: f64, y: &[f64], dy: &mut [f64]) {
    const K2: f64 = 2.959_122_082_86;
    const M0: f64 = 1.000_005_976_82;
    const M: [f64; 5] = [
        0.000_954_786_104_043,
        0.000_285_583_733_151,
        0.000_043_727_316_454_6,
        0.000_051_775_913_844_9,
        0.000_002_777_777_777_78,
    ];
    let pos = |j: usize| [y[3 * j], y[3 * j + 1], y[3 * j + 2]];
    let norm3 = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).powf(1.5);
    let r3: Vec<f64> = (0..5).map(|j| norm3(pos(j))).collect();
    dy[..15].copy_from_slice(&y[15..30]);
    for j in 0..5 {
        let pj = pos(j);
        for c in 0..3 {
            let mut a = -(M0 + M[j]) * pj[c] / r3[j];
            for k in (0..5).filter(|&k| k != j) {
                let pk = pos(k);
                let d3 = norm3([pk[0] - pj[0], pk[1] - pj[1], pk[2] - pj[2]]);
                a += M[k] * ((pk[c] - pj[c]) / d3 - pk[c] / r3[k]);
            }
            dy[15 + 3 * j + c] = K2 * a;
        }
    }
}

/// The 25 problems A1 … E5.
pub fn all() -> Vec<Problem> {
    let mut c4_y0 = vec![0.0; 51];
    c4_y0[0] = 1.0;
    let mut c_y0 = vec![0.0; 10];
    c_y0[0] = 1.0;
    vec![
        p("A1", vec![1.0], |_, y, d| d[0] = -y[0]),
        p("A2", vec![1.0], |_, y, d| d[0] = -0.5 * y[0].powi(3)),
        p("A3", vec![1.0], |t, y, d| d[0] = y[0] * t.cos()),
        p("A4", vec![1.0], |_, y, d| {
            d[0] = 0.25 * y[0] * (1.0 - y[0] / 20.0)
        }),
        p("A5", vec![4.0], |t, y, d| d[0] = (y[0] - t) / (y[0] + t)),
        p("B1", vec![1.0, 3.0], |_, y, d| {
            d[0] = 2.0 * (y[0] - y[0] * y[1]);
            d[1] = -(y[1] - y[0] * y[1]);
        }),
        p("B2", vec![2.0, 0.0, 1.0], |_, y, d| {
            d[0] = -y[0] + y[1];
            d[1] = y[0] - 2.0 * y[1] + y[2];
            d[2] = y[1] - y[2];
        }),
        p("B3", vec![1.0, 0.0, 0.0], |_, y, d| {
            d[0] = -y[0];
            d[1] = y[0] - y[1] * y[1];
            d[2] = y[1] * y[1];
        }),
        p("B4", vec![3.0, 0.0, 0.0], |_, y, d| {
            let r = (y[0] * y[0] + y[1] * y[1]).sqrt();
            d[0] = -y[1] - y[0] * y[2] / r;
            d[1] = y[0] - y[1] * y[2] / r;
            d[2] = y[0] / r;
        }),
        p("B5", vec![0.0, 1.0, 1.0], |_, y, d| {
            d[0] = y[1] * y[2];
            d[1] = -y[0] * y[2];
            d[2] = -0.51 * y[0] * y[1];
        }),
        p("C1", c_y0.clone(), |_, y, d| {
            d[0] = -y[0];
            for i in 1..9 {
                d[i] = y[i - 1] - y[i];
            }
            d[9] = y[8];
        }),
        p("C2", c_y0.clone(), |_, y, d| {
            d[0] = -y[0];
            for i in 1..9 {
                d[i] = i as f64 * y[i - 1] - (i + 1) as f64 * y[i];
            }
            d[9] = 9.0 * y[8];
        }),
        p("C3", c_y0, |_, y, d| {
            d[0] = -2.0 * y[0] + y[1];
            for i in 1..9 {
                d[i] = y[i - 1] - 2.0 * y[i] + y[i + 1];
            }
            d[9] = y[8] - 2.0 * y[9];
        }),
        p("C4", c4_y0, |_, y, d| {
            let n = 51;
            d[0] = -2.0 * y[0] + y[1];
            for i in 1..n - 1 {
                d[i] = y[i - 1] - 2.0 * y[i] + y[i + 1];
            }
            d[n - 1] = y[n - 2] - 2.0 * y[n - 1];
        }),
        p(
            "C5",
            vec![
                3.429_474_151_89,
                3.353_869_597_11,
                1.354_949_017_15,
                6.641_455_425_50,
                5.971_569_578_78,
                2.182_314_997_28,
                11.263_043_720_7,
                14.695_257_679_4,
                6.279_605_250_67,
                -30.155_226_875_9,
                1.656_999_664_04,
                1.437_857_527_21,
                -21.123_835_338_0,
                28.446_509_814_2,
                15.388_265_967_9,
                -0.557_160_570_446,
                0.505_696_783_289,
                0.230_578_543_901,
                -0.415_570_776_342,
                0.365_682_722_812,
                0.169_143_213_293,
                -0.325_325_669_158,
                0.189_706_021_964,
                0.087_726_532_278_0,
                -0.024_047_625_417_0,
                -0.287_659_532_608,
                -0.117_219_543_175,
                -0.176_860_753_121,
                -0.216_393_453_025,
                -0.014_864_789_309_0,
            ],
            five_body,
        ),
        p("D1", kepler_y0(0.1), kepler),
        p("D2", kepler_y0(0.3), kepler),
        p("D3", kepler_y0(0.5), kepler),
        p("D4", kepler_y0(0.7), kepler),
        p("D5", kepler_y0(0.9), kepler),
        p(
            "E1",
            vec![0.671_396_707_141_803, 0.095_400_514_447_474_5],
            |t, y, d| {
                let tp1 = t + 1.0;
                d[0] = y[1];
                d[1] = -(y[1] / tp1 + (1.0 - 0.25 / (tp1 * tp1)) * y[0]);
            },
        ),
        p("E2", vec![2.0, 0.0], |_, y, d| {
            d[0] = y[1];
            d[1] = (1.0 - y[0] * y[0]) * y[1] - y[0];
        }),
        p("E3", vec![0.0, 0.0], |t, y, d| {
            d[0] = y[1];
            d[1] = y[0].powi(3) / 6.0 - y[0] + 2.0 * (2.78535 * t).sin();
        }),
        p("E4", vec![30.0, 0.0], |_, y, d| {
            d[0] = y[1];
            d[1] = 0.032 - 0.4 * y[1] * y[1];
        }),
        p("E5", vec![0.0, 0.0], |t, y, d| {
            d[0] = y[1];
            d[1] = (1.0 + y[1] * y[1]).sqrt() / (25.0 - t);
        }),
    ]
}

/// Work and accuracy of one problem at one tolerance, output at `n_out` equally spaced
/// points of `(0, t_end]`, by the two ways of producing output.
#[derive(Debug, Clone, Copy)]
pub struct Comparison {
    /// RHS evaluations when `advance` cuts a step at every output point.
    pub evals_cut: usize,
    /// RHS evaluations of one `solve_dense` run read back by interpolation.
    pub evals_interp: usize,
    /// Largest error over the output points and components (absolute, against a run at
    /// rtol = atol = 1e-13), each way.
    pub err_cut: f64,
    pub err_interp: f64,
}

impl Comparison {
    /// Evaluations of the cut-step way per evaluation of the interpolating way.
    pub fn ratio(&self) -> f64 {
        self.evals_cut as f64 / self.evals_interp as f64
    }
}

/// Compares the two ways on `pb` at `rtol = atol = tol` with the Adams stepper.
///
/// # Errors
/// Integration failures.
pub fn compare(pb: &Problem, tol: f64, n_out: usize) -> Result<Comparison, OdeError> {
    let ts: Vec<f64> = (1..=n_out)
        .map(|j| pb.t_end * j as f64 / n_out as f64)
        .collect();
    let mut r = Adams::new(Options::with_tol(1e-13))?;
    let reference = solve_dense(&mut r, pb, 0.0, &pb.y0, pb.t_end)?.at(&ts)?;

    let mut cut = Adams::new(Options::with_tol(tol))?;
    cut.restart(pb, 0.0, &pb.y0)?;
    let mut err_cut = 0.0f64;
    for (t, yr) in ts.iter().zip(&reference) {
        cut.advance(pb, *t)?;
        for (a, b) in cut.y().iter().zip(yr) {
            err_cut = err_cut.max((a - b).abs());
        }
    }

    let mut st = Adams::new(Options::with_tol(tol))?;
    let tr = solve_dense(&mut st, pb, 0.0, &pb.y0, pb.t_end)?;
    let mut err_interp = 0.0f64;
    for (y, yr) in tr.at(&ts)?.iter().zip(&reference) {
        for (a, b) in y.iter().zip(yr) {
            err_interp = err_interp.max((a - b).abs());
        }
    }
    Ok(Comparison {
        evals_cut: cut.stats().rhs_evals,
        evals_interp: tr.stats.rhs_evals,
        err_cut,
        err_interp,
    })
}

/// Median of a non-empty list.
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}
