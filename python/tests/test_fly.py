"""smartdust.fly and the 3D FlyCase against ``smartdust fly --json`` / ``--csv``."""

from __future__ import annotations

import csv
import math
import os
import re
import time

import numpy as np
import pytest

import smartdust
from conftest import (
    CASES,
    assert_same_report,
    case_kind,
    cli_error_line,
    interrupted_run,
    run_cli,
    shipped_cases,
)

#: Short flights keep the suite fast (a full shipped case flies 10 to 365 days).
DAYS = "2"
#: 3D cases with seed 003's ``[mission]`` table fly a round trip that only the CLI runs.
MISSION_CASES = [
    p for p in shipped_cases()
    if case_kind(p) == "fly" and re.search(r"(?m)^\[mission\]", p.read_text())
]
FLY_CASES = [p for p in shipped_cases() if case_kind(p) == "fly" and p not in MISSION_CASES]
GEO_VERNAL = CASES / "seed001_geo_vernal.toml"  # eclipses from day 0.5: every CSV column moves
ACS3 = CASES / "seed000_acs3.toml"


@pytest.mark.parametrize("path", FLY_CASES, ids=lambda p: p.stem)
def test_regress_fly_equals_cli_json(path):
    code, cli, err = run_cli("fly", str(path), "--days", DAYS, "--json", "--quiet")
    # A case with [run] targets not reached within DAYS reports them and exits 3.
    assert code == (3 if cli.get("status") == "target_not_reached" else 0), err
    case = smartdust.load_case(path)
    assert isinstance(case, smartdust.FlyCase) and case.kind == "fly"
    f = smartdust.fly(case, days=float(DAYS))
    assert_same_report(f.to_dict(), cli)
    for key in (
        "status", "name", "epoch", "end_epoch", "days_requested", "days_flown",
        "terminal_reason", "delta_a_km", "delta_e", "delta_i_deg", "delta_raan_deg",
        "initial_elements", "final_elements", "eclipses", "model",
    ):
        assert getattr(f, key) == cli[key], key
    assert f.frame == cli["model"]["frame"]
    assert f.stats["rhs_evals"] == cli["stats"]["rhs_evals"]
    assert f.stats["samples"] == cli["stats"]["samples"]


@pytest.mark.parametrize("path", MISSION_CASES, ids=lambda p: p.stem)
def test_fly_refuses_a_debris_mission_case_naming_the_field(path):
    # Flying the orbit without the round trip's legs would be a silently different answer.
    with pytest.raises(smartdust.BadInput, match=r"^mission: .*smartdust fly"):
        smartdust.fly(path, days=float(DAYS))


def test_mission_cases_are_found():
    assert len(MISSION_CASES) >= 4, MISSION_CASES


def test_regress_fly_shadow_override_and_sources_equal_cli():
    code, cli, err = run_cli(
        "fly", str(GEO_VERNAL), "--days", DAYS, "--shadow", "cylindrical", "--json", "--quiet"
    )
    assert code == 0, err
    text = GEO_VERNAL.read_text()
    for source in (GEO_VERNAL, str(GEO_VERNAL), text, smartdust.load_case(GEO_VERNAL)):
        f = smartdust.fly(source, days=float(DAYS), shadow="cylindrical")
        assert f.model["shadow"] == "cylindrical"
        assert_same_report(f.to_dict(), cli)


def test_regress_fly_case_days_are_the_case_files():
    # Without `days` the case's run.days flies: seed 001's GEO case at a day, by text.
    text, n = re.subn(r"(?m)^days = .*$", "days = 1.0", GEO_VERNAL.read_text())
    assert n == 1
    case = smartdust.load_case(text)
    assert case.days == 1.0 and case.source == "<string>"
    f = smartdust.fly(case)
    assert f.days_requested == 1.0 and f.days_flown == 1.0
    assert_same_report(f.to_dict(), smartdust.fly(GEO_VERNAL, days=1.0).to_dict())


def _printed_tolerance(s: str) -> float:
    """Half a unit in the last printed digit of a CSV field (`{:.6}` or `{:.6e}`), plus
    the relative rounding of the decimal→binary parse."""
    mantissa, _, exponent = s.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    half_unit = 0.5 * 10.0 ** (-decimals) * 10.0 ** int(exponent or 0)
    return half_unit * (1 + 1e-9) + 4 * math.ulp(abs(float(s)))


def test_regress_fly_trajectory_equals_cli_csv(tmp_path):
    out = tmp_path / "fly.csv"
    code, _, err = run_cli("fly", str(GEO_VERNAL), "--days", "5", "--csv", str(out), "--quiet")
    assert code == 0, err
    with open(out, newline="") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    tr = smartdust.fly(GEO_VERNAL, days=5.0).trajectory()
    # Every CSV column, same name, same order, plus the state vectors.
    assert list(tr) == header + ["r_vec_km", "v_vec_km_s"]
    assert any(r[header.index("eclipse")] == "1" for r in body)  # the shadow columns move
    for j, name in enumerate(header):
        col = [r[j] for r in body]
        if name == "epoch_utc":
            assert tr[name].tolist() == col
        elif name == "eclipse":
            assert tr[name].dtype == np.bool_
            assert [str(int(b)) for b in tr[name]] == col
        else:
            got = tr[name]
            for x, s in zip(got, col):
                assert abs(x - float(s)) <= _printed_tolerance(s), (name, x, s)


def test_analytic_fly_trajectory_shapes_units_and_vis_viva():
    f = smartdust.fly(ACS3, days=1.0)
    tr = f.trajectory()
    n = f.stats["samples"]
    assert n > 2
    for k, v in tr.items():
        assert isinstance(v, np.ndarray) and v.shape[0] == n, k
        if k in ("r_vec_km", "v_vec_km_s"):
            assert v.shape == (n, 3) and v.dtype == np.float64
        elif k == "epoch_utc":
            assert v.dtype.kind == "U"
        elif k != "eclipse":
            assert v.shape == (n,) and v.dtype == np.float64, k
    assert tr["epoch_utc"][0] == f.epoch and tr["epoch_utc"][-1] == f.end_epoch
    assert tr["t_days"][0] == 0.0 and tr["t_days"][-1] == f.days_flown
    # The ends are the report's elements (same state, same conversion).
    for k, v in f.initial_elements.items():
        assert tr[k][0] == v, k
    for k, v in f.final_elements.items():
        assert tr[k][-1] == v, k
    # r in km and v in km/s in the case frame: |r| is the r_km column (a rotation changes
    # the rounding only) and vis-viva 1/a = 2/r − v²/μ holds with the case's μ (km³/s²);
    # near-circular LEO, so 2/r and v²/μ do not cancel: a few ulp of relative error.
    r = np.linalg.norm(tr["r_vec_km"], axis=1)
    np.testing.assert_allclose(r, tr["r_km"], rtol=1e-14, atol=0)
    mu = f.model["constants"]["mu_km3_s2"]
    v2 = np.sum(tr["v_vec_km_s"] ** 2, axis=1)
    np.testing.assert_allclose(1.0 / (2.0 / r - v2 / mu), tr["a_km"], rtol=1e-12, atol=0)
    # ACS3's force terms (j2, sail, drag), each a magnitude in km/s².
    assert [k for k in tr if k.startswith("accel_")] == [
        f"accel_{t}_km_s2" for t in f.model["terms"]
    ]
    assert np.all(tr["accel_j2_km_s2"] > 1e-6) and np.all(tr["accel_j2_km_s2"] < 1e-4)
    assert np.all((tr["shadow_factor"] >= 0) & (tr["shadow_factor"] <= 1))


def test_regress_load_case_kinds_follow_the_case_tables():
    for path in shipped_cases():
        kind = case_kind(path)
        if kind == "min_time":
            continue
        case = smartdust.load_case(path)
        assert case.kind == kind, path.name
        cls = {"planar": smartdust.Case, "fly": smartdust.FlyCase, "mission": smartdust.MissionCase}
        assert isinstance(case, cls[kind]), path.name


def test_regress_fly_of_a_planar_case_is_the_cli_error():
    path = CASES / "spsd1.toml"
    code, cli, err = run_cli("fly", str(path), "--json")
    assert code == 2
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.load_case(path, kind="fly")
    assert str(e.value) == cli_error_line(err) == cli["error"]
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.fly(path)
    assert str(e.value) == cli["error"]
    with pytest.raises(TypeError):
        smartdust.fly(42)


def test_regress_bad_kind_names_the_argument():
    with pytest.raises(smartdust.BadInput, match="planar | fly | mission") as e:
        smartdust.load_case(ACS3, kind="3d")
    assert e.value.field == "kind"


@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        (["--days", "0"], {"days": 0.0}),
        (["--days", "40000"], {"days": 40000.0}),
        (["--shadow", "umbra"], {"shadow": "umbra"}),
    ],
    ids=["days_zero", "days_past_a_century", "shadow_unknown"],
)
def test_regress_fly_bad_override_is_the_cli_error(cli_args, kwargs):
    code, cli, err = run_cli("fly", str(ACS3), *cli_args, "--json")
    assert code == 2
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.fly(ACS3, **kwargs)
    assert str(e.value) == cli["error"] == cli_error_line(err)
    assert e.value.field == cli["field"]


GEO_COAST = """
name = "GEO coast"
epoch = "2018-03-20T16:15:00Z"
[orbit]
a_km = 42164.1696
i_deg = 0.0
[sail]
model = "ideal_flat"
a_c_mm_s2 = {a_c}
"""


def test_regress_fly_bad_case_value_names_the_field(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(GEO_COAST.format(a_c=-1.0))
    code, cli, err = run_cli("fly", str(p), "--json")
    assert code == 2
    assert cli["field"] == "sail.a_c_mm_s2"
    for source in (p, p.read_text()):
        with pytest.raises(smartdust.BadInput) as e:
            smartdust.load_case(source)
        assert e.value.field == cli["field"]
    assert str(e.value) == cli["error"]  # the message does not name the file
    # The same case as a dict.
    d = {
        "name": "GEO coast", "epoch": "2018-03-20T16:15:00Z",
        "orbit": {"a_km": 42164.1696, "i_deg": 0.0},
        "sail": {"model": "ideal_flat", "a_c_mm_s2": -1.0},
    }
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.load_case(d)
    assert str(e.value) == cli["error"]
    d["sail"]["a_c_mm_s2"] = 0.05
    assert smartdust.load_case(d).kind == "fly"
    p.write_text(GEO_COAST.format(a_c=0.05))
    code, cli, err = run_cli("fly", str(p), "--days", "1", "--json")
    assert code == 0, err
    assert_same_report(smartdust.fly(d, days=1.0).to_dict(), cli)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
def test_regress_ctrl_c_stops_a_flight():
    # 200 days of ACS3 in LEO take ~35 s; Ctrl-C after 1 s stops it at the next step.
    code, out, err, latency = interrupted_run(
        "smartdust.fly(case, days=200.0)", [str(ACS3)], lambda _: time.sleep(1.0), 60
    )
    assert code == 130, (out, err)
    assert "interrupted" in out
    # One engine step (≪ 1 ms) plus the 50 ms signal poll; generous for a loaded machine.
    assert latency < 2.0, latency
