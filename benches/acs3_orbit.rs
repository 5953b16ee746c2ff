//! One ACS3 orbit (000 eq 32, orbit-averaged NRLMSISE-00, `cases/acs3_raise_nrlmsise00.toml`)
//! flown with the exact full-dynamics optimum against POINT (issue 10 item 7): wall time,
//! right-hand-side evaluations and law calls. The two variants alternate within one run,
//! 7 repetitions each, medians printed with the load average. The POINT table is built
//! once before timing (a process builds each grid once, `point_table`).
//!
//! Run: `cargo bench --bench acs3_orbit`

use std::time::Instant;

use smartdust::fly::{fly, FlyCase};

const CASE: &str = "cases/acs3_raise_nrlmsise00.toml";
const ORBIT_DAYS: f64 = 0.068_810_5;

fn case(optimum: &str) -> FlyCase {
    let text = std::fs::read_to_string(CASE).expect("run from the crate root");
    let text = text.replace("optimum = \"point\"", &format!("optimum = \"{optimum}\""));
    FlyCase::from_toml_str(&text, CASE).expect("case")
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn main() {
    let variants = [("exact", case("exact")), ("point", case("point"))];
    // Warm-up: builds the POINT table and touches the code.
    for (_, c) in &variants {
        fly(c, Some(ORBIT_DAYS), &mut |_| true).expect("fly");
    }
    let mut wall = [Vec::new(), Vec::new()];
    let mut work = [(0, 0, 0.0); 2];
    for _ in 0..7 {
        for (k, (_, c)) in variants.iter().enumerate() {
            let t0 = Instant::now();
            let f = fly(c, Some(ORBIT_DAYS), &mut |_| true).expect("fly");
            wall[k].push(t0.elapsed().as_secs_f64() * 1e3);
            let calls = f
                .law_counts
                .iter()
                .find(|e| e.0 == "calls")
                .map_or(0, |e| e.1);
            work[k] = (
                f.result.stats.rhs_evals,
                calls,
                f.last.a_km - f.initial.a_km,
            );
        }
    }
    println!(
        "one ACS3 orbit ({CASE}, {ORBIT_DAYS} d), load average {}",
        load()
    );
    let [we, wp] = wall;
    let (me, mp) = (median(we), median(wp));
    for (k, (name, _)) in variants.iter().enumerate() {
        let m = if k == 0 { me } else { mp };
        let (rhs, calls, da) = work[k];
        println!(
            "  {name:>5}: median {m:8.1} ms over 7 runs, {rhs} rhs evaluations, {calls} law calls, {:.2} µs per call all-in, Δa {da:.6} km",
            1e3 * m / calls.max(1) as f64
        );
    }
    println!("  exact / POINT wall time: {:.2}", me / mp);
}
