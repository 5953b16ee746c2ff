"""smartdust: optimal steering laws for Sun-pointing smart dust and solar sails.

A binding of the ``smartdust`` Rust crate: every number is computed by the same library
code as the ``smartdust`` command line, and each result's ``to_dict()`` is the object the
matching command prints with ``--json`` for the same input. Units are in the names
(``_deg``, ``_mm_s2``, ``_days``, ``_re`` for Earth radii).

Functions: :func:`load_case` (a planar :class:`Case`, a 3D :class:`FlyCase` or a
:class:`MissionCase`, by the case file's tables), :func:`propagate`, :func:`region`,
:func:`analytic`, :func:`design`, :meth:`Case.solve`; the Earth-orbit engine's
:func:`fly`, :func:`mission` and :func:`ephem`. Errors: :class:`BadInput` (a ``ValueError``),
:class:`NotConverged`, :class:`IntegratorFailure`, :class:`OutputError`, all
:class:`SmartdustError`.

Example::

    import smartdust
    sol = smartdust.load_case("cases/spsd1.toml").solve()
    sol.switches_deg            # [119.644..., 151.564..., 208.435..., 240.355...]
    tr = sol.trajectory()       # dict of NumPy arrays: nu_deg, t_days, a_km, e, tau, S_W ...
    f = smartdust.fly("cases/seed000_acs3.toml", days=1)
    f.delta_a_km                # the osculating a lost in a day (km)
    f.trajectory()["a_km"]      # the --csv columns as NumPy arrays
"""

from ._errors import (
    BadInput,
    IntegratorFailure,
    NotConverged,
    OutputError,
    SmartdustError,
)
from ._smartdust import (
    Analytic,
    Case,
    Design,
    Ephemeris,
    Flight,
    FlyCase,
    FlyResult,
    MissionCase,
    MissionResult,
    Region,
    Solution,
    SteeredSolution,
    __version__,
    analytic,
    design,
    ephem,
    fly,
    load_case,
    mission,
    propagate,
    region,
)

__all__ = [
    "Analytic",
    "BadInput",
    "Case",
    "Design",
    "Ephemeris",
    "Flight",
    "FlyCase",
    "FlyResult",
    "IntegratorFailure",
    "MissionCase",
    "MissionResult",
    "NotConverged",
    "OutputError",
    "Region",
    "SmartdustError",
    "Solution",
    "SteeredSolution",
    "__version__",
    "analytic",
    "design",
    "ephem",
    "fly",
    "load_case",
    "mission",
    "propagate",
    "region",
]
