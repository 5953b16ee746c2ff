"""SPSD1 of seed 002 from Python: solve the min on-time law, plot τ(ν) and ω − δ, and run
a small region sweep split into shards with concurrent.futures, merged by point index.

    python examples/python/spsd1.py [--out DIR]

Writes DIR/spsd1_law.png and DIR/spsd1_region.png (DIR defaults to examples/python/out).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import smartdust

HERE = Path(__file__).resolve().parent
CASE = HERE.parents[1] / "cases" / "spsd1.toml"


def solve_and_plot(out: Path) -> smartdust.Solution:
    case = smartdust.load_case(CASE)
    sol = case.solve()
    print(f"{case.name}: {sol.status}, on-arcs {sol.on_arcs_deg} deg, "
          f"on-fraction {sol.on_fraction:.6f}, residual {sol.residual_norm:.1e}")
    tr = sol.trajectory(samples=1441)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax1.step(tr["nu_deg"], tr["tau"], where="post", color="tab:red")
    ax1.set_ylabel("ECS state τ")
    ax1.set_yticks([0, 1])
    ax1.set_title(f"{case.name}: min on-time law (n = {sol.n}, a_pmin = {sol.a_pmin_mm_s2} mm/s²)")
    ax2.plot(tr["nu_deg"], tr["omega_minus_delta_deg"], color="tab:blue")
    ax2.axhline(0.0, color="grey", lw=0.5)
    for a, b in sol.on_arcs_deg:
        for ax in (ax1, ax2):
            ax.axvspan(a, b, color="tab:red", alpha=0.12, lw=0)
    ax2.set_ylabel("ω − δ (deg)")
    ax2.set_xlabel("true anomaly ν (deg)")
    ax2.set_xlim(0, 360)
    ax2.set_xticks(range(0, 361, 45))
    fig.tight_layout()
    path = out / "spsd1_law.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")
    return sol


def sharded_region(out: Path, shards: int = 4) -> dict:
    """The region and a 9 × 9 on-time map, in `shards` shards run concurrently (each
    shard single-threaded in Rust; the GIL is released, so threads run in parallel),
    merged by point index: the same numbers as one unsharded sweep."""
    case = smartdust.load_case(CASE)
    kw = dict(points=11, on_time_map=True, map_points=9, threads=1)
    t = time.perf_counter()
    with cf.ThreadPoolExecutor(max_workers=shards) as pool:
        parts = list(pool.map(lambda i: smartdust.region(case, shard=(i, shards), **kw), range(shards)))
    wall = time.perf_counter() - t
    boundary = {}
    for p in parts:
        b = p.boundary
        for j, k in enumerate(b["index"]):
            boundary[int(k)] = (b["n"][j], b["a_pmin_min_mm_s2"][j], b["a_pmin_max_mm_s2"][j])
    n, lo, hi = (np.array(c) for c in zip(*(boundary[k] for k in sorted(boundary))))
    maps = [p.on_time_map for p in parts if p.on_time_map is not None]
    order = np.argsort(np.concatenate([m["index"][:, 0] for m in maps]))
    cells = {k: np.concatenate([m[k] for m in maps])[order] for k in ("n", "a_pmin_mm_s2", "on_fraction")}
    whole = smartdust.region(case, **kw)
    assert np.array_equal(cells["on_fraction"], whole.on_time_map["on_fraction"])
    assert np.array_equal(hi, whole.boundary["a_pmin_max_mm_s2"])
    print(f"region: {len(boundary)} boundary points and {cells['n'].size} map cells in {shards} shards, "
          f"{wall:.2f} s; merged = unsharded")

    fig, ax = plt.subplots(figsize=(7, 5))
    ax.fill_between(n, lo, hi, color="0.92", label="admissible region S")
    ax.plot(n, hi, "k-", label="a_pmin^(max) = a*")
    ax.plot(n, lo, "k--", label="a_pmin^(min) = a*/n")
    sc = ax.scatter(cells["n"], cells["a_pmin_mm_s2"], c=cells["on_fraction"], cmap="viridis", s=40)
    fig.colorbar(sc, ax=ax, label="ECS on-fraction (min on-time)")
    ax.plot([case.n], [case.a_pmin_mm_s2], "r*", ms=12, label=case.name)
    ax.set_xlabel("n = a_pmax / a_pmin")
    ax.set_ylabel("a_pmin (mm/s²)")
    ax.set_title(f"{case.name}'s orbit: region S and min on-time map ({shards} shards merged)")
    # Lower left is empty (below a*/n), so the legend hides no map cell.
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    path = out / "spsd1_region.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")
    return cells


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "out")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    solve_and_plot(args.out)
    sharded_region(args.out)


if __name__ == "__main__":
    main()
