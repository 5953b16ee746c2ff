//! Steering-law cost per call (issue 10 item 7): the exact full-dynamics optimum
//! (`steering::full_optimum`) against a POINT lookup (`steering::point`, 000's steps
//! ΔR = 1.21, ΔΛ = 1° on the semi-major-axis domain R ∈ [1/4, 55]) and McInnes' law, on
//! 1000 fixed random geometries with λ̂ = v̂. Median ns per call over 15 repetitions.
//!
//! The exact optimum is timed twice in the same run: as it is now (slope-root outer
//! search) and the pre-change baseline (`steering_baseline/nested_brent.rs`), with the
//! work each did (circle solves per call) and the largest value the new method loses to
//! the baseline over the sample (negative = never worse).
//!
//! Run: `cargo bench --bench steering`

#[path = "steering_baseline/mod.rs"]
mod steering_baseline;

use std::hint::black_box;
use std::time::Instant;

use smartdust::force::plate::FreeMolecular;
use smartdust::steering::cone::locally_optimal_normal;
use smartdust::steering::full_optimum::FullProblem;
use smartdust::steering::point::{PointGrid, PointTable, PrimerDomain};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn unit(&mut self) -> [f64; 3] {
        let z = 2.0 * self.uniform() - 1.0;
        let phi = std::f64::consts::TAU * self.uniform();
        let s = (1.0 - z * z).sqrt();
        [s * phi.cos(), s * phi.sin(), z]
    }
}

fn time_per_call(samples: usize, mut f: impl FnMut()) -> f64 {
    let runs: Vec<f64> = (0..15)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e9 / samples as f64
        })
        .collect();
    median(runs)
}

fn main() {
    let fm = FreeMolecular::SEED000;
    let mut rng = Rng(12345);
    let geo: Vec<([f64; 3], [f64; 3], f64)> = (0..1000)
        .map(|_| {
            let ratio = (0.25f64.ln() + (220f64).ln() * rng.uniform()).exp();
            (rng.unit(), rng.unit(), ratio)
        })
        .collect();
    let t0 = Instant::now();
    let table = PointTable::build(
        PointGrid {
            domain: PrimerDomain::Velocity { increase: true },
            r_min: 0.25,
            r_max: 55.0,
            ratio_step: 1.21,
            angle_step: 1f64.to_radians(),
        },
        fm,
    )
    .expect("table");
    let build_s = t0.elapsed().as_secs_f64();
    let mut inner = 0usize;
    let exact = time_per_call(geo.len(), || {
        inner = 0;
        for (s, v, r) in &geo {
            let p = FullProblem::new(s, v, v, r * fm.c_d_face_on(), 1.0, fm).expect("problem");
            let sol = p.solve();
            inner += sol.inner_solves;
            black_box(sol.best.n_hat);
        }
    });
    let mut inner_old = 0usize;
    let baseline = time_per_call(geo.len(), || {
        inner_old = 0;
        for (s, v, r) in &geo {
            let p = steering_baseline::nested_brent::FullProblem::new(
                s,
                v,
                v,
                r * fm.c_d_face_on(),
                1.0,
                fm,
            )
            .expect("problem");
            let sol = p.solve();
            inner_old += sol.inner_solves;
            black_box(sol.best.n_hat);
        }
    });
    let (mut worst_loss, mut fallbacks) = (f64::NEG_INFINITY, 0usize);
    for (s, v, r) in &geo {
        let a = r * fm.c_d_face_on();
        let new = FullProblem::new(s, v, v, a, 1.0, fm)
            .expect("problem")
            .solve();
        let old = steering_baseline::nested_brent::FullProblem::new(s, v, v, a, 1.0, fm)
            .expect("problem")
            .solve();
        fallbacks += new.fallbacks;
        worst_loss = worst_loss.max((old.best.value - new.best.value) / (a + fm.c_d_face_on()));
    }
    let point = time_per_call(geo.len(), || {
        for (s, v, r) in &geo {
            black_box(table.lookup(s, v, v, *r).expect("lookup").n_hat);
        }
    });
    let cone = time_per_call(geo.len(), || {
        for (s, v, _) in &geo {
            black_box(locally_optimal_normal(s, v).expect("cone").n_hat);
        }
    });
    println!(
        "exact full-dynamics optimum: median {exact:.0} ns per call ({:.1} circle solves, {:.3} Brent fallbacks per call)",
        inner as f64 / geo.len() as f64,
        fallbacks as f64 / geo.len() as f64
    );
    println!(
        "baseline (nested Brent, before): median {baseline:.0} ns per call ({:.1} circle solves per call); \
         largest relative value lost by the new method: {worst_loss:.1e}",
        inner_old as f64 / geo.len() as f64
    );
    println!(
        "POINT lookup ({} entries, {} kB, built in {build_s:.2} s on {} threads): median {point:.0} ns per call",
        table.len(),
        table.bytes() / 1024,
        rayon::current_num_threads()
    );
    println!("McInnes cone law: median {cone:.0} ns per call");
}
