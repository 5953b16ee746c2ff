"""Seed 001's GEO sail at the March equinox, flown from Python with the Earth-orbit engine:
osculating a and e, the shadow factor through the eclipse season, and the Sun–Earth–sail
angle from smartdust.ephem at the same epochs.

    python examples/python/fly_geo.py [--out DIR] [--days DAYS]

Writes DIR/fly_geo.png (DIR defaults to examples/python/out).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import smartdust

HERE = Path(__file__).resolve().parent
CASE = HERE.parents[1] / "cases" / "seed001_geo_vernal.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "out")
    ap.add_argument("--days", type=float, default=20.0)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    case = smartdust.load_case(CASE, kind="fly")  # a FlyCase (the file has an epoch, no [thrust])
    f = smartdust.fly(case, days=args.days)
    print(f"{f.name}: {f.days_flown} days, {f.terminal_reason}; Δa {f.delta_a_km:+.3f} km, "
          f"Δe {f.delta_e:+.2e}, {f.eclipses['count']} eclipses "
          f"(longest {f.eclipses['longest_minutes']:.1f} min); {f.stats['rhs_evals']} RHS evaluations")
    tr = f.trajectory()  # the --csv columns as NumPy arrays, plus r_vec_km / v_vec_km_s
    sun = smartdust.ephem(tr["epoch_utc"], frame=f.frame)  # same frame as the trajectory
    cos = np.sum(tr["r_vec_km"] * sun.sun_km, axis=1) / (tr["r_km"] * sun.sun_distance_au * 149_597_870.7)
    angle_deg = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))

    t = tr["t_days"]
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    axes[0].plot(t, tr["a_km"] - tr["a_km"][0], color="tab:blue")
    axes[0].set_ylabel("a − a0 (km)")
    axes[1].plot(t, tr["e"], color="tab:green")
    axes[1].set_ylabel("e")
    axes[2].plot(t, tr["shadow_factor"], color="k", lw=0.8)
    axes[2].set_ylabel("shadow factor")
    axes[2].set_ylim(-0.05, 1.05)
    axes[3].plot(t, angle_deg, color="tab:orange", lw=0.8)
    axes[3].set_ylabel("Sun–Earth–sail (deg)")
    axes[3].set_ylim(0, 180)
    axes[3].set_xlabel(f"days since {f.epoch}")
    # The engine's located eclipses (entry/exit to the ms), shaded on every panel.
    t0 = np.datetime64(f.epoch.rstrip("Z"))
    day = np.timedelta64(86_400_000, "ms")
    for e in f.eclipses["list"]:
        a = (np.datetime64(e["entry"].rstrip("Z")) - t0) / day
        b = (np.datetime64((e["exit"] or f.end_epoch).rstrip("Z")) - t0) / day
        for ax in axes:
            ax.axvspan(a, b, color="tab:red", alpha=0.3, lw=0)
    axes[0].set_title(f"{f.name}\n{f.model['sail']} sail, a_c = {f.model['a_c_mm_s2']:.4g} mm/s², "
                      f"{f.model['shadow']} shadow; red: the {f.eclipses['count']} eclipses", fontsize=9)
    fig.tight_layout()
    path = args.out / "fly_geo.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
