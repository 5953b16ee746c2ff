"""Case.solve on every shipped case against ``smartdust solve --json``."""

from __future__ import annotations

import math

import numpy as np
import pytest

import smartdust
from conftest import (
    CASES,
    PLANAR_KINDS,
    assert_same_report,
    case_kind,
    cli_error_line,
    run_cli,
    shipped_cases,
)


@pytest.mark.parametrize("path", shipped_cases(), ids=lambda p: p.stem)
def test_regress_solve_equals_cli_json(path):
    kind = case_kind(path)
    if kind == "min_time":
        pytest.skip(
            "minimum-time Earth-orbit solve: minutes to hours per case, no Python binding;"
            " tested in the Rust suite (tests/mintime)"
        )
    code, cli, err = run_cli("solve", str(path), "--json")
    if kind != "planar":
        # A 3D `fly` / `mission` case is not a planar case: `smartdust solve` refuses it
        # (exit 2) and so does the binding's planar loader, with the same one-line message
        # (load_case alone reads it as a FlyCase / MissionCase: test_fly, test_mission).
        if code != 2:
            pytest.skip(f"`smartdust solve` now accepts {kind} cases (exit {code})")
        with pytest.raises(smartdust.BadInput) as e:
            smartdust.load_case(path, kind="planar")
        assert str(e.value) == cli_error_line(err)
        assert e.value.field == cli.get("field")
        return
    if code == 2:
        # SPSD2 / SPSD3: outside the admissible interval (raised by solve, same message).
        with pytest.raises(smartdust.BadInput) as e:
            smartdust.load_case(path).solve()
        assert str(e.value) == cli_error_line(err)
        assert e.value.field == cli.get("field")
        return
    assert code == 0, err
    assert smartdust.load_case(path).problem in PLANAR_KINDS
    sol = smartdust.load_case(path).solve()
    assert_same_report(sol.to_dict(), cli)
    assert sol.status == cli["status"] == "converged"
    assert sol.converged
    assert sol.residual_norm == cli["residual_norm"]
    if "switches_deg" in cli:
        assert sol.switches_deg == cli["switches_deg"]
        assert [list(a) for a in sol.on_arcs_deg] == cli["on_arcs_deg"]
        assert sol.a_pmin_mm_s2 == cli["a_pmin_mm_s2"]
        assert sol.J == cli["J"]
        assert sol.lambda0 == cli["lambda0"]
        assert sol.stats["rhs_evals"] == cli["stats"]["rhs_evals"]
        assert sol.stats["iterations"] == cli["stats"]["iterations"]
    else:
        assert isinstance(sol, smartdust.SteeredSolution)
        assert sol.a_c_mm_s2 == cli["a_c_mm_s2"]
        assert [[a, b] for a, b in zip(sol.alpha["nu_deg"], sol.alpha["alpha_deg"])] == cli["alpha_deg"]


def test_regress_solve_dop853_equals_cli_json():
    path = CASES / "spsd1.toml"
    code, cli, err = run_cli("solve", str(path), "--integrator", "dop853", "--json")
    assert code == 0, err
    sol = smartdust.load_case(path).solve(integrator="dop853")
    assert sol.integrator == "dop853"
    assert_same_report(sol.to_dict(), cli)


def test_paper_spsd1_law_eq27_to_the_printed_digit():
    sol = smartdust.load_case(CASES / "spsd1.toml").solve()
    # Seed 002 eq (27): on [119.6, 151.6) ∪ [208.4, 240.4) deg.
    assert [round(s, 1) for s in sol.switches_deg] == [119.6, 151.6, 208.4, 240.4]
    assert sol.max_abs_omega_minus_delta_deg < 0.25


N_SAMPLES = 1441


@pytest.fixture(scope="module")
def spsd1():
    return smartdust.load_case(CASES / "spsd1.toml").solve()


def test_analytic_trajectory_shapes_and_units(spsd1):
    tr = spsd1.trajectory()
    keys = {
        "nu_deg", "t_days", "a_km", "a_over_a0", "e", "e_over_e0", "omega_deg",
        "delta_deg", "omega_minus_delta_deg", "tau", "S_W", "S_W_threshold",
    }
    assert set(tr) == keys
    for k, v in tr.items():
        assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (N_SAMPLES,), k
    case = smartdust.load_case(CASES / "spsd1.toml")
    # ν in deg on [0, 360], evenly spaced.
    np.testing.assert_allclose(tr["nu_deg"], np.linspace(0.0, 360.0, N_SAMPLES), rtol=0, atol=1e-12)
    # Initial state: a0 in km, e0; t and δ start at zero.
    assert tr["a_km"][0] == pytest.approx(case.a0_km, rel=1e-15)
    assert tr["e"][0] == pytest.approx(case.e0, rel=1e-15)
    assert tr["t_days"][0] == 0.0 and tr["delta_deg"][0] == 0.0
    # t in days: one revolution ends at the solution's t_f.
    assert tr["t_days"][-1] == pytest.approx(spsd1.t_f_days, rel=1e-12)
    # δ = Ω⊕ t with Ω⊕ ≈ 0.9856 deg/day.
    np.testing.assert_allclose(tr["delta_deg"][1:] / tr["t_days"][1:], 360 / 365.2564, rtol=1e-4)
    np.testing.assert_allclose(tr["omega_minus_delta_deg"], tr["omega_deg"] - tr["delta_deg"], atol=1e-12)
    assert np.max(np.abs(tr["omega_minus_delta_deg"])) <= spsd1.max_abs_omega_minus_delta_deg + 1e-9
    # τ is bang-bang and on exactly inside the on-arcs, where S_W exceeds its threshold.
    assert set(np.unique(tr["tau"])) == {0.0, 1.0}
    inside = np.zeros(N_SAMPLES, bool)
    for a, b in spsd1.on_arcs_deg:
        inside |= (tr["nu_deg"] > a + 1e-9) & (tr["nu_deg"] < b - 1e-9)
    assert np.all(tr["tau"][inside] == 1.0)
    assert np.all(tr["S_W"][inside] > tr["S_W_threshold"][inside])
    off = ~inside & (np.min(np.abs(tr["nu_deg"][:, None] - np.array(spsd1.switches_deg)), axis=1) > 1e-6)
    assert np.all(tr["tau"][off] == 0.0)


def test_analytic_trajectory_sample_count_and_bound(spsd1):
    assert spsd1.trajectory(samples=7)["nu_deg"].shape == (7,)
    with pytest.raises(smartdust.BadInput, match="samples"):
        spsd1.trajectory(samples=1)


def test_regress_not_converged_carries_the_solution():
    case = smartdust.load_case(CASES / "spsd1.toml")
    with pytest.raises(smartdust.NotConverged) as e:
        case.solve(max_iterations=1)
    err = e.value
    assert isinstance(err, RuntimeError) and isinstance(err, smartdust.SmartdustError)
    assert err.exit_code == 3
    assert str(err).startswith("solve did not converge: ")
    assert err.solution is not None and not err.solution.converged
    assert err.solution.status.startswith("not converged")
    assert err.residual_norm == err.solution.residual_norm and err.residual_norm > 1e-10
    # check=False returns it instead; same numbers as the raised one.
    sol = case.solve(max_iterations=1, check=False)
    assert sol.to_dict()["status"] == err.solution.status
    assert sol.residual_norm == err.residual_norm


def test_regress_not_converged_matches_cli_exit_3(tmp_path):
    text = (CASES / "spsd1.toml").read_text().replace("[solver]\n", "[solver]\nmax_iterations = 1\n")
    assert "max_iterations = 1" in text
    p = tmp_path / "one_iteration.toml"
    p.write_text(text)
    code, cli, err = run_cli("solve", str(p), "--json")
    assert code == 3
    sol = smartdust.load_case(p).solve(check=False)
    assert_same_report(sol.to_dict(), cli)
    with pytest.raises(smartdust.NotConverged) as e:
        smartdust.load_case(p).solve()
    assert str(e.value) == cli_error_line(err)


def test_regress_tolerance_override_is_the_case_files():
    case = smartdust.load_case(CASES / "spsd1.toml")
    text = (CASES / "spsd1.toml").read_text().replace("rtol = 1e-12\natol = 1e-12", "rtol = 1e-10\natol = 1e-10")
    assert "rtol = 1e-10" in text
    a = case.solve(rtol=1e-10, atol=1e-10)
    b = smartdust.load_case(text).solve()
    assert a.rtol == 1e-10
    assert a.switches_deg == b.switches_deg and a.stats["rhs_evals"] == b.stats["rhs_evals"]
    assert not math.isclose(a.stats["rhs_evals"], case.solve().stats["rhs_evals"], rel_tol=0)
