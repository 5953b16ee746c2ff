"""smartdust.ephem against ``smartdust ephem --json``."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

import smartdust
from conftest import assert_same_report, run_cli

EPOCHS = ["2018-03-20T16:15:00Z", "2026-03-20T00:00:00Z", "2022-07-01T12:00:00.250Z"]
AU_KM = 149_597_870.7


def _cli(*args):
    cmd = ["ephem"]
    for e in EPOCHS:
        cmd += ["--epoch", e]
    code, out, err = run_cli(*cmd, *args, "--json")
    assert code == 0, err
    return out


@pytest.mark.parametrize(
    "frame, sun", [("eme2000", "analytic"), ("ecliptic_j2000", "two_body")]
)
def test_regress_ephem_equals_cli_json(frame, sun):
    cli = _cli("--frame", frame, "--sun", sun)
    e = smartdust.ephem(EPOCHS, frame=frame, sun=sun)
    assert_same_report(e.to_dict(), cli)
    assert e.frame == cli["frame"] == frame
    assert e.model == cli["model"]
    assert e.epoch.tolist() == [r["epoch"] for r in cli["rows"]]
    assert e.sun_km.tolist() == [r["sun_km"] for r in cli["rows"]]
    assert e.moon_km.tolist() == [r["moon_km"] for r in cli["rows"]]
    assert e.sun_distance_au.tolist() == [r["sun_distance_au"] for r in cli["rows"]]
    assert e.moon_distance_km.tolist() == [r["moon_distance_km"] for r in cli["rows"]]


def test_analytic_ephem_shapes_and_units():
    e = smartdust.ephem(EPOCHS)
    n = len(EPOCHS)
    assert len(e) == n
    assert e.sun_km.shape == (n, 3) and e.moon_km.shape == (n, 3)
    assert e.sun_km.dtype == np.float64 and e.sun_distance_au.shape == (n,)
    # km: the Sun about 1 au away (0.983 to 1.017 au), the Moon 356 500 to 406 700 km.
    np.testing.assert_allclose(np.linalg.norm(e.sun_km, axis=1) / AU_KM, e.sun_distance_au, rtol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(e.moon_km, axis=1), e.moon_distance_km, rtol=1e-15)
    assert np.all((e.sun_distance_au > 0.983) & (e.sun_distance_au < 1.017))
    assert np.all((e.moon_distance_km > 356_000) & (e.moon_distance_km < 407_000))
    # At the March equinox of 2018 (16:15 UTC) the Sun is on the EME2000 +x axis to within
    # the 0.0056° of precession since J2000 plus the equinox's own rounding to the minute.
    s = e.sun_km[0] / np.linalg.norm(e.sun_km[0])
    assert s[0] > 0.99999 and abs(s[2]) < 2e-3
    # Ecliptic frame: the same vectors rotated about x by the J2000 obliquity, the Sun in
    # the ecliptic plane to within the two-body/analytic series' latitude (< 1e-5 rad).
    ecl = smartdust.ephem(EPOCHS, frame="ecliptic_j2000")
    np.testing.assert_allclose(np.linalg.norm(ecl.sun_km, axis=1), np.linalg.norm(e.sun_km, axis=1), rtol=1e-14)
    assert np.all(np.abs(ecl.sun_km[:, 2] / np.linalg.norm(ecl.sun_km, axis=1)) < 1e-4)


def test_regress_ephem_epoch_types_are_the_same_instants():
    ref = smartdust.ephem(EPOCHS[:2])
    as_datetime = [
        dt.datetime(2018, 3, 20, 16, 15, tzinfo=dt.timezone.utc),
        dt.datetime(2026, 3, 20, 1, 0, tzinfo=dt.timezone(dt.timedelta(hours=1))),
    ]
    as_datetime64 = np.array(["2018-03-20T16:15", "2026-03-20T00:00"], dtype="datetime64[s]")
    naive = [dt.datetime(2018, 3, 20, 16, 15), dt.datetime(2026, 3, 20)]
    for epochs in (as_datetime, as_datetime64, naive, tuple(EPOCHS[:2])):
        got = smartdust.ephem(epochs)
        assert got.epoch.tolist() == ref.epoch.tolist()
        assert got.sun_km.tolist() == ref.sun_km.tolist()
    # One epoch alone is a list of one.
    one = smartdust.ephem(EPOCHS[0])
    assert one.sun_km.shape == (1, 3) and one.sun_km.tolist() == ref.sun_km[:1].tolist()
    assert smartdust.ephem(np.datetime64("2018-03-20T16:15")).epoch.tolist() == ref.epoch[:1].tolist()


def test_regress_ephem_bad_epoch_is_the_cli_error_naming_its_index():
    code, cli, err = run_cli("ephem", "--epoch", "2018-13-01", "--json")
    assert code == 2 and cli["field"] == "--epoch"
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.ephem([EPOCHS[0], "2018-13-01"])
    assert e.value.field == "epochs[1]"
    # The same message after the field's name.
    assert str(e.value).split(": ", 1)[1] == cli["error"].split(": ", 1)[1]


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"epochs": [1.5]}, "epochs[0]"),
        ({"epochs": []}, "epochs"),
        ({"epochs": EPOCHS, "frame": "gcrf"}, "frame"),
        ({"epochs": EPOCHS, "sun": "de440"}, "sun"),
        ({"epochs": ["2016-12-31T23:59:60Z"]}, "epochs[0]"),
    ],
    ids=["float", "empty", "frame", "sun", "leap_second"],
)
def test_regress_ephem_bad_input_names_the_field(kwargs, field):
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.ephem(**kwargs)
    assert e.value.field == field
    assert str(e.value).startswith(field + ": ")
