"""propagate, analytic and design against the CLI's ``--json``."""

from __future__ import annotations

import numpy as np
import pytest

import smartdust
from conftest import CASES, assert_same_report, cli_error_line, run_cli

PRINTED_LAW = [119.6, 151.6, 208.4, 240.4]


@pytest.mark.parametrize("integrator", ["adams", "dop853"])
def test_regress_propagate_equals_cli_json(integrator):
    path = CASES / "spsd1.toml"
    code, cli, err = run_cli(
        "propagate", str(path), "--switches-deg", ",".join(map(str, PRINTED_LAW)),
        "--integrator", integrator, "--json",
    )
    assert code == 0, err
    f = smartdust.propagate(smartdust.load_case(path), PRINTED_LAW, integrator=integrator)
    assert_same_report(f.to_dict(), cli)
    assert f.switches_deg == cli["switches_deg"]
    assert f.terminal_residual == cli["terminal_residual"]
    assert f.final_state == cli["final_state"]
    assert f.max_abs_omega_minus_delta_deg == cli["max_abs_omega_minus_delta_deg"]


def test_regress_propagate_tau0_on_equals_cli_json():
    path = CASES / "spsd1_exact.toml"
    code, cli, err = run_cli("propagate", str(path), "--switches-deg", "90,270", "--tau0", "1", "--json")
    assert code == 0, err
    f = smartdust.propagate(smartdust.load_case(path), [90, 270], tau0=1)
    assert_same_report(f.to_dict(), cli)


def test_regress_propagate_steered_sail_refused_as_by_the_cli():
    path = CASES / "geosail_steered.toml"
    code, cli, err = run_cli("propagate", str(path), "--switches-deg", "90,270", "--json")
    assert code == 2
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.propagate(smartdust.load_case(path), [90, 270])
    assert str(e.value) == cli_error_line(err)
    assert e.value.field == "thrust.model" == cli["field"]


@pytest.mark.parametrize(
    "switches, tau0, field",
    [([151.6, 119.6], 0, "--switches-deg[1]"), ([10, 400], 0, "--switches-deg[1]"), ([90], 2, "--tau0")],
)
def test_regress_propagate_bad_law_names_the_flag(switches, tau0, field):
    case = smartdust.load_case(CASES / "spsd1.toml")
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.propagate(case, switches, tau0=tau0)
    assert e.value.field == field
    assert field in str(e.value)
    code, _, err = run_cli(
        "propagate", str(CASES / "spsd1.toml"), "--switches-deg", ",".join(map(str, switches)),
        "--tau0", str(tau0),
    )
    assert code == 2 and field in cli_error_line(err)
    if field != "--tau0":  # the CLI parses --tau0 as text first ("2": must be 0 or 1)
        assert cli_error_line(err) == str(e.value)


@pytest.mark.parametrize("args", [{}, {"rp_re": 11.0, "ra_re": 30.0, "n": 1.5, "r_star_re": 18.0}])
def test_regress_analytic_equals_cli_json(args):
    flags = [x for k, v in args.items() for x in (f"--{k.replace('_', '-')}", str(v))]
    code, cli, err = run_cli("analytic", *flags, "--json")
    assert code == 0, err
    a = smartdust.analytic(**args)
    assert_same_report(a.to_dict(), cli)
    assert a.a_pmin_max_eq39_mm_s2 == cli["a_pmin_max_eq39_mm_s2"]
    assert a.delta_t_sp_days == cli["delta_t_sp_days"]
    g = a.g_table
    assert all(v.shape == (len(cli["g_table"]),) for v in g.values())
    assert list(g["g_exact"]) == [r["g_exact"] for r in cli["g_table"]]
    ra = a.ra_sweep
    assert all(v.shape == (len(cli["ra_sweep"]),) for v in ra.values())
    assert list(ra["delta_t_sp_days"]) == [r["delta_t_sp_days"] for r in cli["ra_sweep"]]


def test_analytic_g_closed_form_against_the_table():
    g = smartdust.analytic().g_table
    np.testing.assert_allclose(g["g_exact"], 3 * np.pi / (1 - g["e0"] ** 2) ** 1.5, rtol=1e-14)


@pytest.mark.parametrize(
    "kwargs, field",
    [({"rp_re": 0.5}, "--rp-re"), ({"ra_re": 10.0}, "--ra-re"), ({"n": 2.5}, "--n")],
)
def test_regress_analytic_bad_input_names_the_flag(kwargs, field):
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.analytic(**kwargs)
    assert e.value.field == field
    flags = [x for k, v in kwargs.items() for x in (f"--{k.replace('_', '-')}", str(v))]
    code, _, err = run_cli("analytic", *flags)
    assert code == 2 and cli_error_line(err) == str(e.value)


def test_regress_design_equals_cli_json():
    code, cli, err = run_cli("design", "--n", "1.8", "--a-pmin-mm-s2", "0.0794", "--rp-re", "11", "--json")
    assert code == 0, err
    d = smartdust.design(n=1.8, a_pmin_mm_s2=0.0794, rp_re=11)
    assert_same_report(d.to_dict(), cli)
    assert d.ra_re_min == cli["ra_re_min"] and d.ra_re_max == cli["ra_re_max"]
    # README: SPSD1 is admissible for r_a in 19.588 – 37.329 R⊕.
    assert (round(d.ra_re_min, 3), round(d.ra_re_max, 3)) == (19.588, 37.329)
    scan = d.scan
    assert scan["ra_re"].shape == scan["a_star_mm_s2"].shape == (len(cli["scan_ra_re_a_star_mm_s2"]),)
    assert np.all(np.diff(scan["a_star_mm_s2"]) > 0)


def test_regress_design_with_case_and_range_equals_cli_json():
    path = CASES / "spsd1_exact.toml"
    code, cli, err = run_cli(
        "design", "--n", "1.8", "--a-pmin-mm-s2", "0.1487", "--rp-re", "11",
        "--ra-re-range", "30,80", "--case", str(path), "--json",
    )
    assert code == 0, err
    d = smartdust.design(
        n=1.8, a_pmin_mm_s2=0.1487, rp_re=11, ra_re_range=(30, 80), case=smartdust.load_case(path)
    )
    assert_same_report(d.to_dict(), cli)


def test_regress_design_bad_range_names_the_flag():
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.design(n=1.8, a_pmin_mm_s2=0.0794, rp_re=11, ra_re_range=(30, 20))
    code, _, err = run_cli(
        "design", "--n", "1.8", "--a-pmin-mm-s2", "0.0794", "--rp-re", "11", "--ra-re-range", "30,20"
    )
    assert code == 2 and cli_error_line(err) == str(e.value)
    assert e.value.field == "--ra-re-range (high end)"
