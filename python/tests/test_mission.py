"""smartdust.mission against ``smartdust mission --json`` (short runs: --days 10)."""

from __future__ import annotations

import os
import re
import time
from typing import Any

import numpy as np
import pytest

import smartdust
from conftest import CASES, assert_same_report, cli_error_line, interrupted_run, run_cli

REAL_SKY = CASES / "spsd1_real_sky.toml"
#: Wall times of the run and of each revolution's re-solve and flight.
WALL_KEYS = ("wall_ms", "solve_ms", "engine_ms")


def without_wall_times(d: Any) -> Any:
    if isinstance(d, dict):
        return {k: without_wall_times(v) for k, v in d.items() if k not in WALL_KEYS}
    if isinstance(d, list):
        return [without_wall_times(v) for v in d]
    return d


@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        ([], {}),
        (["--perturbations", "none", "--open-loop"], {"perturbations": "none", "open_loop": True}),
    ],
    ids=["closed_loop", "open_loop_unperturbed"],
)
def test_regress_mission_equals_cli_json(cli_args, kwargs):
    code, cli, err = run_cli("mission", str(REAL_SKY), "--days", "10", *cli_args, "--json", "--quiet")
    assert code == 0, err
    case = smartdust.load_case(REAL_SKY)
    assert isinstance(case, smartdust.MissionCase) and case.kind == "mission"
    m = smartdust.mission(case, days=10.0, **kwargs)
    assert_same_report(without_wall_times(m.to_dict()), without_wall_times(cli))
    for key in (
        "name", "epoch", "sky", "perturbations", "open_loop", "days", "revolutions",
        "max_apse_error_deg", "failed_revolutions", "final_a_km", "final_e", "engine_rhs_evals",
    ):
        assert getattr(m, key) == cli[key], key
    rows = cli["per_revolution"]
    cols = m.per_revolution()
    assert set(cols) == set(rows[0])
    assert cols["revolution"].dtype == np.int64 and cols["revolution"].tolist() == list(range(1, len(rows) + 1))
    for key in ("day", "apse_error_deg", "a_km", "e", "on_fraction"):
        assert cols[key].dtype == np.float64 and cols[key].tolist() == [r[key] for r in rows], key
    assert cols["status"] == [r["status"] for r in rows]
    assert cols["switches_deg"] == [r["switches_deg"] for r in rows]


@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        (["--days", "0"], {"days": 0.0}),
        (["--perturbations", "drag"], {"perturbations": "drag"}),
        (["--model-passes", "4"], {"model_passes": 4}),
    ],
    ids=["days", "perturbations", "model_passes"],
)
def test_regress_mission_bad_option_is_the_cli_error(cli_args, kwargs):
    code, cli, err = run_cli("mission", str(REAL_SKY), *cli_args, "--json", "--quiet")
    assert code == 2
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.mission(REAL_SKY, **kwargs)
    assert str(e.value) == cli["error"] == cli_error_line(err)
    assert e.value.field == cli["field"]


def test_regress_mission_aim_off_equals_cli_json():
    # One full-model correction pass aiming off only the apse line (the README's flagship
    # setting), 5 days: two revolutions.
    code, cli, err = run_cli(
        "mission", str(REAL_SKY), "--days", "5", "--model-passes", "1", "--aim-off", "apse",
        "--json", "--quiet",
    )
    assert code == 0, err
    assert cli["model_passes"] == 1 and cli["revolutions"] >= 2
    for aim_off in ("apse", ["apse"], ("apse",), " apse"):
        m = smartdust.mission(REAL_SKY, days=5.0, model_passes=1, aim_off=aim_off)
        assert_same_report(without_wall_times(m.to_dict()), without_wall_times(cli))
    # All three parts is the default.
    code, cli, err = run_cli(
        "mission", str(REAL_SKY), "--days", "5", "--model-passes", "1", "--json", "--quiet"
    )
    assert code == 0, err
    m = smartdust.mission(REAL_SKY, days=5.0, model_passes=1, aim_off="a,e,apse")
    assert_same_report(without_wall_times(m.to_dict()), without_wall_times(cli))


@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        (["--aim-off", "apse"], {"aim_off": "apse"}),
        (["--model-passes", "1", "--aim-off", "raan"], {"model_passes": 1, "aim_off": "raan"}),
        (["--model-passes", "1", "--aim-off", "a,a"], {"model_passes": 1, "aim_off": ["a", "a"]}),
        (["--model-passes", "1", "--aim-off", ""], {"model_passes": 1, "aim_off": []}),
    ],
    ids=["without_model_passes", "unknown_element", "given_twice", "empty"],
)
def test_regress_mission_bad_aim_off_is_the_cli_error(cli_args, kwargs):
    code, cli, err = run_cli("mission", str(REAL_SKY), *cli_args, "--json", "--quiet")
    assert code == 2, err
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.mission(REAL_SKY, **kwargs)
    assert str(e.value) == cli["error"] == cli_error_line(err)
    assert e.value.field == cli["field"] == "--aim-off"


def test_regress_mission_aim_off_of_another_type_names_the_option():
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.mission(REAL_SKY, model_passes=1, aim_off=3)
    assert e.value.field == "--aim-off"
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.mission(REAL_SKY, model_passes=1, aim_off=["a", 1])
    assert e.value.field == "--aim-off"


def test_regress_mission_bad_case_value_is_the_cli_error(tmp_path):
    bad, k = re.subn(r"(?m)^n = .*$", "n = 2.5", REAL_SKY.read_text())
    assert k == 1
    p = tmp_path / "bad.toml"
    p.write_text(bad)
    code, cli, err = run_cli("mission", str(p), "--json", "--quiet")
    assert code == 2 and cli["field"] == "thrust.n"
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.load_case(p)
    assert str(e.value) == cli["error"] and e.value.field == "thrust.n"


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
def test_regress_ctrl_c_stops_a_mission_after_the_revolution_in_flight():
    # A year is ~90 revolutions of 0.1 to 0.5 s each (re-solve and flight, measured at a
    # load average of 11 on 2 cores): ~25 s. Ctrl-C after 2 s stops it once the
    # revolution in flight has been flown, well before the year is done.
    code, out, err, latency = interrupted_run(
        "smartdust.mission(case, days=365.0)", [str(REAL_SKY)], lambda _: time.sleep(2.0), 120
    )
    assert code == 130, (out, err)
    assert "interrupted" in out
    # One revolution plus the 50 ms poll; generous for a loaded machine.
    assert latency < 5.0, latency
