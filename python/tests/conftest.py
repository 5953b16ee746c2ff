"""Shared fixtures: the repository's shipped cases and the built ``smartdust`` CLI, whose
``--json`` output every Python result is checked against."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import pytest

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
CLI = Path(os.environ.get("SMARTDUST_BIN", ROOT / "target" / "release" / "smartdust"))


def run_cli(*args: str, cwd: Optional[Path] = None) -> Tuple[int, Dict[str, Any], str]:
    """Runs the CLI; returns (exit code, the JSON object on stdout, stderr)."""
    if not CLI.exists():
        pytest.fail(f"{CLI} not built: run `cargo build --release` first (./test.sh does)")
    p = subprocess.run(
        [str(CLI), *args], capture_output=True, text=True, cwd=cwd or ROOT, timeout=600
    )
    out = json.loads(p.stdout) if p.stdout.strip().startswith("{") else {}
    return p.returncode, out, p.stderr


def interrupted_run(
    call: str, args: List[str], wait: Callable[[subprocess.Popen], None], timeout: float
) -> Tuple[int, str, str, float]:
    """Runs ``call`` (Python source using ``case``, the case loaded from ``args[0]``, and
    ``sys.argv``) in a child interpreter, waits for it to print ``started``, calls
    ``wait(child)``, sends SIGINT and collects it. The child exits 130 and prints
    ``interrupted`` when the call raises ``KeyboardInterrupt``, 0 and ``finished`` when it
    returns. Returns (exit code, stdout after ``started``, stderr, seconds from the signal
    to the child's exit)."""
    script = (
        "import sys, time, smartdust\n"
        "case = smartdust.load_case(sys.argv[1])\n"
        "print('started', flush=True)\n"
        "t = time.perf_counter()\n"
        "try:\n"
        f"    {call}\n"
        "except KeyboardInterrupt:\n"
        "    print(f'interrupted after {time.perf_counter() - t:.3f} s', flush=True)\n"
        "    sys.exit(130)\n"
        "print('finished', flush=True)\n"
    )
    p = subprocess.Popen(
        [sys.executable, "-c", script, *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "started"
    wait(p)
    t = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err, time.perf_counter() - t


def cli_error_line(stderr: str) -> str:
    """The CLI's one-line error message (after ``error: ``)."""
    lines = [l for l in stderr.splitlines() if l.startswith("error: ")]
    assert lines, f"no error line in {stderr!r}"
    return lines[-1][len("error: ") :]


def without_wall_time(d: Any) -> Any:
    """A report with every ``wall_ms`` removed: the one field that differs between runs."""
    if isinstance(d, dict):
        return {k: without_wall_time(v) for k, v in d.items() if k != "wall_ms"}
    if isinstance(d, list):
        return [without_wall_time(v) for v in d]
    return d


def assert_same_report(py: Dict[str, Any], cli: Dict[str, Any]) -> None:
    """Same keys and the same numbers to the last bit (NaN equal to NaN), wall time aside."""
    a, b = without_wall_time(py), without_wall_time(cli)
    # JSON has no NaN: the CLI prints null where the Rust value is NaN.
    assert json.dumps(a, sort_keys=True, allow_nan=True).replace("NaN", "null") == json.dumps(
        b, sort_keys=True
    )


def shipped_cases() -> List[Path]:
    return sorted(CASES.glob("*.toml"))


try:  # Python >= 3.11
    import tomllib as _toml
except ImportError:  # pragma: no cover - older Pythons
    try:
        import tomli as _toml  # type: ignore[no-redef]
    except ImportError:
        _toml = None  # type: ignore[assignment]

#: The planar problems of `smartdust solve` (src/case.rs, ``[problem] kind``).
PLANAR_KINDS = {"min_on_time", "min_a_pmin", "max_a_pmin", "min_a_c"}


def case_kind(path: Path) -> str:
    """What a shipped case file is, read from its TOML as the crate reads it:

    * ``"min_time"``: ``[problem] kind = "min_time_..."`` (the Earth-orbit minimum-time
      solves, minutes each; tested by their own binding's tests);
    * ``"planar"``: no top-level ``epoch`` (src/case.rs has none) — a `smartdust solve` case;
    * ``"mission"``: an ``epoch`` and a ``[thrust]`` table (src/mission/case.rs);
    * ``"fly"``: an ``epoch`` otherwise — a 3D case of `smartdust fly` (src/fly/case.rs
      requires ``name``, ``epoch`` and ``[orbit]``).

    Skips the calling test when no TOML reader is available (Python < 3.11 without tomli).
    """
    if _toml is None:
        pytest.skip("needs tomllib (Python >= 3.11) or tomli to classify case files")
    with open(path, "rb") as f:
        doc = _toml.load(f)
    problem = doc.get("problem")
    kind = problem.get("kind") if isinstance(problem, dict) else None
    if isinstance(kind, str) and kind.startswith("min_time"):
        return "min_time"
    if "epoch" not in doc:
        return "planar"
    return "mission" if "thrust" in doc else "fly"
