"""region: the admissible region and the on-time map against ``smartdust region --json``;
shards, resumable CSVs, the GIL released and Ctrl-C honoured during a sweep."""

from __future__ import annotations

import os
import sys
import threading
import time

import numpy as np
import pytest

import smartdust
from conftest import CASES, ROOT, assert_same_report, cli_error_line, interrupted_run, run_cli

SPSD1 = CASES / "spsd1.toml"


@pytest.fixture(scope="module")
def case():
    return smartdust.load_case(SPSD1)


def test_regress_region_equals_cli_json(case):
    code, cli, err = run_cli("region", str(SPSD1), "--points", "11", "--quiet", "--json")
    assert code == 0, err
    r = smartdust.region(case, points=11)
    assert_same_report(r.to_dict(), cli)
    b = r.boundary
    assert set(b) == {
        "index", "n", "a_pmin_min_mm_s2", "a_pmin_max_mm_s2", "a_pmin_min_eq41_mm_s2",
        "a_pmin_max_eq39_mm_s2", "min_converged", "max_converged", "min_residual_norm",
        "max_residual_norm", "min_on_fraction", "max_on_fraction",
    }
    for k, v in b.items():
        assert v.shape == (11,), k
    assert b["index"].dtype == np.int64 and b["min_converged"].dtype == np.bool_
    assert list(b["a_pmin_min_mm_s2"]) == [row["a_pmin_min_mm_s2"] for row in cli["rows"]]
    assert list(b["n"]) == [row["n"] for row in cli["rows"]]
    # The grid is evenly spaced on [n_min, n_max] (to rounding: the crate computes it).
    np.testing.assert_allclose(b["n"], np.linspace(1.0, 2.0, 11), rtol=0, atol=1e-15)
    # mm/s²: a_max = a* at every n, a_min = a*/n (README: to 1e-9).
    np.testing.assert_allclose(b["a_pmin_max_mm_s2"], r.a_star_mm_s2, rtol=1e-9)
    np.testing.assert_allclose(b["a_pmin_min_mm_s2"], r.a_star_mm_s2 / b["n"], rtol=1e-9)
    assert r.a_star_mm_s2 == pytest.approx(0.097359557, abs=1e-9)
    assert r.on_time_map is None


def test_regress_on_time_map_equals_cli_json_as_2d_arrays(case):
    code, cli, err = run_cli(
        "region", str(SPSD1), "--points", "3", "--on-time-map", "--map-points", "5", "--quiet", "--json"
    )
    assert code == 0, err
    r = smartdust.region(case, points=3, on_time_map=True, map_points=5)
    assert_same_report(r.to_dict(), cli)
    m = r.on_time_map
    for k, v in m.items():
        assert v.shape == (5, 5), k
    assert m["n_arcs"].dtype == np.int64 and m["converged"].dtype == np.bool_
    flat = cli["on_time_map"]
    assert list(m["on_fraction"].ravel()) == [c["on_fraction"] for c in flat]
    # Row i is one n; columns go down the interval from fraction 0.975 to 0.025.
    assert np.all(m["n"] == m["n"][:, :1])
    np.testing.assert_allclose(m["fraction_of_interval"][0], np.linspace(0.975, 0.025, 5), atol=1e-15)
    # On-time grows with a_pmin falling: the more the ECS must help.
    assert np.all(np.diff(m["on_fraction"], axis=1) > 0)
    assert np.all(m["converged"])


def test_regress_shards_merge_to_the_unsharded_sweep(case):
    full = smartdust.region(case, points=9, on_time_map=True, map_points=4)
    parts = [smartdust.region(case, points=9, on_time_map=True, map_points=4, shard=(i, 3)) for i in range(3)]
    assert [p.to_dict()["shard"] for p in parts] == ["0/3", "1/3", "2/3"]
    code, cli, err = run_cli("region", str(SPSD1), "--points", "9", "--shard", "1/3", "--quiet", "--json",
                             "--on-time-map", "--map-points", "4")
    assert code == 0, err
    assert_same_report(parts[1].to_dict(), cli)
    merged = {}
    for p in parts:
        b = p.boundary
        for i, k in enumerate(b["index"]):
            merged[int(k)] = {key: v[i] for key, v in b.items()}
    assert sorted(merged) == list(range(9))
    fb = full.boundary
    for key in fb:
        np.testing.assert_array_equal(np.array([merged[k][key] for k in range(9)]), fb[key])
    rows = np.concatenate([p.on_time_map["on_fraction"] for p in parts if p.on_time_map is not None])
    idx = np.concatenate([p.on_time_map["index"][:, 0] for p in parts if p.on_time_map is not None])
    np.testing.assert_array_equal(rows[np.argsort(idx)], full.on_time_map["on_fraction"])


def test_regress_region_csv_is_the_clis_byte_for_byte(case, tmp_path):
    py_csv, cli_csv = tmp_path / "py.csv", tmp_path / "cli.csv"
    smartdust.region(case, points=7, csv=py_csv)
    code, _, err = run_cli("region", str(SPSD1), "--points", "7", "--csv", str(cli_csv), "--quiet")
    assert code == 0, err
    assert py_csv.read_bytes() == cli_csv.read_bytes()


@pytest.mark.parametrize(
    "kwargs, field",
    [({"points": 0}, "--points"), ({"n_min": 0.5}, "--n-min"), ({"n_max": 3.0}, "--n-max"),
     ({"threads": 0}, "--threads"), ({"on_time_map": True, "map_points": 1}, "--map-points"),
     ({"shard": "3/3"}, "shard")],
)
def test_regress_region_bad_input_names_the_flag(case, kwargs, field):
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.region(case, **kwargs)
    assert e.value.field == field
    flags = []
    for k, v in kwargs.items():
        if v is True:
            flags.append(f"--{k.replace('_', '-')}")
        else:
            flags += [f"--{k.replace('_', '-')}", str(v)]
    code, _, err = run_cli("region", str(SPSD1), *flags, "--quiet")
    assert code == 2 and cli_error_line(err) == str(e.value)


def test_regress_long_sweep_completes_with_every_cell_converged(case):
    # The README's 21 × 21 on-time map (441 solves) and a 51-point boundary.
    t = time.perf_counter()
    r = smartdust.region(case, on_time_map=True, map_points=21)
    wall = time.perf_counter() - t
    m = r.on_time_map
    assert m["on_fraction"].shape == (21, 21)
    assert int(m["converged"].sum()) == 441
    assert r.boundary["n"].shape == (51,)
    d = r.to_dict()
    assert d["status"] == "converged" and d["stats"]["solves"] == 2 * 51 + 441 + 2
    print(f"21 x 21 map + 51-point boundary: {wall:.2f} s")


def test_regress_gil_is_released_during_a_sweep(case):
    ticks = 0
    done = threading.Event()
    out = {}

    def work():
        out["r"] = smartdust.region(case, on_time_map=True, map_points=8, points=5)
        done.set()

    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    th.join()
    # The sweep takes well over 100 ms; with the GIL held this loop could not run.
    assert ticks > 20, ticks
    assert out["r"].on_time_map["converged"].all()


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
def test_regress_ctrl_c_stops_a_sweep_and_the_journal_resumes(case, tmp_path):
    map_csv = tmp_path / "map.csv"
    journal = tmp_path / "map.csv.journal"

    def until_first_cell(p):
        # Interrupt once the map is under way: its first cell is in the journal. (A fixed
        # 1.5 s sleep raced with the sweep on an idle machine, where one thread now maps
        # all 441 cells in about that time.)
        deadline = time.perf_counter() + 30
        while time.perf_counter() < deadline and p.poll() is None:
            if journal.exists() and len(journal.read_text().splitlines()) >= 2:
                break
            time.sleep(0.002)

    code, out, err, latency = interrupted_run(
        "smartdust.region(case, on_time_map=True, map_points=21, map_csv=sys.argv[2],"
        " threads=1)",
        [str(SPSD1), str(map_csv)],
        until_first_cell,
        60,
    )
    assert code == 130, (out, err)
    assert "interrupted" in out
    assert latency < 2.0, latency  # within one point (≈ 10–50 ms) plus the 50 ms poll
    assert not map_csv.exists() and journal.exists()
    finished = len(journal.read_text().splitlines()) - 1
    assert 0 < finished < 441
    # The rerun resumes from the journal and equals an uninterrupted run.
    resumed = smartdust.region(case, on_time_map=True, map_points=21, map_csv=map_csv)
    code, _, cli_err = run_cli(
        "region", str(SPSD1), "--on-time-map", "--map-points", "21", "--map-csv",
        str(tmp_path / "cli.csv"), "--quiet",
    )
    assert code == 0, cli_err
    assert map_csv.read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert resumed.on_time_map["converged"].all()
