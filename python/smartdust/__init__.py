"""smartdust: optimal steering laws for Sun-pointing smart dust and solar sails.

A binding of the ``smartdust`` Rust crate: every number is computed by the same library
code as the ``smartdust`` command line, so ``Solution.to_dict()`` equals ``smartdust solve
--json`` for the same case. Units are in the names (``_deg``, ``_mm_s2``, ``_days``).

>>> import smartdust
>>> sol = smartdust.load_case("cases/spsd1.toml").solve()    # doctest: +SKIP
>>> sol.switches_deg                                          # doctest: +SKIP
[119.64437..., 151.56457..., 208.43542..., 240.35563...]
"""

from ._errors import (
    BadInput,
    IntegratorFailure,
    NotConverged,
    OutputError,
    SmartdustError,
)
from ._smartdust import Case, Solution, __version__, load_case

__all__ = [
    "BadInput",
    "Case",
    "IntegratorFailure",
    "NotConverged",
    "OutputError",
    "SmartdustError",
    "Solution",
    "__version__",
    "load_case",
]
