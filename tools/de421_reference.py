"""Writes tests/astro/data/de421_geocentric.csv: geocentric Sun and Moon from JPL DE421.

The reference the ephemeris tests (tests/astro/ephem.rs) measure Meeus' series against.
DE421 (Folkner et al. 2008) is a numerically integrated ephemeris in the ICRF, which
agrees with EME2000 to 0.02 arcsec (frame bias), far below the errors measured.

Needs the PyPI packages `de421` (which ships the DE421 Chebyshev coefficients as .npy
files) and `jplephem<2` (the 1.x reader of that format):
    python3 -m venv /tmp/ephref && /tmp/ephref/bin/pip install 'jplephem<2' de421 numpy
    /tmp/ephref/bin/python tools/de421_reference.py

Epochs: N = 800 instants from 2000-01-01T00:00 TDB to 2035-12-31 TDB, evenly spaced by a
step (16.43 d) incommensurate with the month, so the Moon's errors are sampled at all
phases. Columns: jd_tdb, Sun x, y, z, Moon x, y, z (km, ICRF/EME2000, geometric: no light
time or aberration).
"""

import os

import de421
from jplephem import Ephemeris

N = 800
JD0 = 2451544.5  # 2000-01-01T00:00 TDB
JD1 = 2464693.5  # 2036-01-01T00:00 TDB

eph = Ephemeris(de421)
# Earth = EMB - Moon_geocentric / (1 + EMRAT), EMRAT = GM_Earth / GM_Moon of DE421.
emrat = eph.EMRAT
out = os.path.join(os.path.dirname(__file__), "..", "tests", "astro", "data", "de421_geocentric.csv")
with open(out, "w") as f:
    f.write("jd_tdb,sun_x_km,sun_y_km,sun_z_km,moon_x_km,moon_y_km,moon_z_km\n")
    for k in range(N):
        jd = JD0 + (JD1 - JD0) * k / (N - 1)
        moon = eph.position("moon", jd)[:, 0]  # geocentric in the JPL series
        earth = eph.position("earthmoon", jd)[:, 0] - moon / (1.0 + emrat)
        sun = eph.position("sun", jd)[:, 0] - earth
        row = [f"{jd:.6f}"] + [f"{v:.3f}" for v in list(sun) + list(moon)]
        f.write(",".join(row) + "\n")
print("wrote", out)
