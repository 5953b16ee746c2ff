"""The exceptions of smartdust, one per exit code of the ``smartdust`` command line.

Each carries the same one-line message the command prints after ``error:``.
"""

from __future__ import annotations

from typing import Any, Optional


class SmartdustError(Exception):
    """Base class of every smartdust error. ``exit_code`` is the CLI's exit code for it."""

    exit_code: int = 1


class BadInput(SmartdustError, ValueError):
    """A case or argument that cannot be used (CLI exit code 2).

    The message names the field (``thrust.n``, ``orbit.e0``, ``--points``) and the bound,
    exactly as the command line prints it; ``field`` is that name when the error has one.
    """

    exit_code = 2
    field: Optional[str] = None


class NotConverged(SmartdustError, RuntimeError):
    """A solve that did not converge (CLI exit code 3).

    ``reason`` says why, ``residual_norm`` is the shooting residual it stopped at, and
    ``solution`` is the unconverged :class:`smartdust.Solution` (its ``status`` is
    ``"not converged: ..."``), for inspection; nothing in it is an answer.
    """

    exit_code = 3
    reason: str = ""
    residual_norm: float = float("nan")
    solution: Any = None


class IntegratorFailure(SmartdustError, ArithmeticError):
    """The integrator could not continue (step size underflow, non-finite state): CLI
    exit code 4."""

    exit_code = 4


class OutputError(SmartdustError, OSError):
    """A sweep's CSV or journal could not be read, written or resumed (CLI exit code 5)."""

    exit_code = 5
