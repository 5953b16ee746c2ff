"""load_case: paths, TOML text and dicts, validated with the CLI's messages."""

from __future__ import annotations

import pathlib

import pytest

import smartdust
from conftest import CASES, cli_error_line, run_cli

SPSD1 = CASES / "spsd1.toml"


def spsd1_dict():
    return {
        "name": "SPSD1",
        "orbit": {"rp_re": 11.0, "ra_re": 23.0},
        "thrust": {"model": "spsd", "n": 1.8, "a_pmin_mm_s2": 0.0794},
        "problem": {"kind": "min_on_time"},
    }


def test_regress_path_text_and_dict_give_the_same_case():
    by_path = smartdust.load_case(SPSD1)
    by_str_path = smartdust.load_case(str(SPSD1))
    by_text = smartdust.load_case(SPSD1.read_text())
    by_dict = smartdust.load_case(spsd1_dict())
    assert by_path.to_dict() == by_str_path.to_dict() == by_text.to_dict() == by_dict.to_dict()
    assert by_path.source == str(SPSD1) and by_text.source == "<string>" and by_dict.source == "<dict>"
    assert (by_path.name, by_path.problem, by_path.thrust_model, by_path.n) == ("SPSD1", "min_on_time", "spsd", 1.8)
    assert by_dict.solve().switches_deg == by_path.solve().switches_deg


def write(tmp_path: pathlib.Path, text: str) -> pathlib.Path:
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p


BAD = {
    "n out of bounds": (("\nn = 1.8\n", "\nn = 2.5\n"), "thrust.n"),
    "negative a_pmin": (("a_pmin_mm_s2 = 0.0794", "a_pmin_mm_s2 = -1.0"), "thrust.a_pmin_mm_s2"),
    "rtol out of bounds": (("rtol = 1e-12", "rtol = 0.5"), "solver.rtol"),
    "unknown integrator": (('integrator = "adams"', 'integrator = "rk4"'), "solver.integrator"),
    "unknown dynamics": (('dynamics = "paper"', 'dynamics = "newtonian"'), "model.dynamics"),
    "unknown problem": (('kind = "min_on_time"', 'kind = "max_fun"'), "problem.kind"),
    "unknown key": (("[orbit]\n", "[orbit]\ncolour = 1\n"), None),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_regress_bad_case_raises_bad_input_with_the_cli_message(tmp_path, name):
    (old, new), field = BAD[name]
    text = SPSD1.read_text()
    assert old in text
    p = write(tmp_path, text.replace(old, new, 1))
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.load_case(p)
    err = e.value
    assert isinstance(err, ValueError) and err.exit_code == 2
    assert err.field == field
    if field:
        assert str(err).startswith(field)
    code, cli, stderr = run_cli("solve", str(p), "--json")
    assert code == 2
    assert str(err) == cli_error_line(stderr) == cli["error"]
    assert cli["field"] == field


def test_regress_dict_errors_name_the_field():
    d = spsd1_dict()
    d["thrust"]["n"] = 2.5
    with pytest.raises(smartdust.BadInput, match=r"^thrust\.n = 2\.5 is out of bounds: must be in \[1, 2\]$") as e:
        smartdust.load_case(d)
    assert e.value.field == "thrust.n"
    d = spsd1_dict()
    del d["orbit"]["ra_re"]
    with pytest.raises(smartdust.BadInput, match="orbit"):
        smartdust.load_case(d)
    with pytest.raises(TypeError):
        smartdust.load_case({"orbit": {"rp_re": object()}})


def test_regress_missing_file_is_bad_input():
    with pytest.raises(smartdust.BadInput, match="cannot read case file"):
        smartdust.load_case(CASES / "no_such_case.toml")


@pytest.mark.parametrize(
    "kwargs, field",
    [({"rtol": 1.0}, "solver.rtol"), ({"atol": 0.0}, "solver.atol"),
     ({"integrator": "rk4"}, "solver.integrator"), ({"max_iterations": 0}, "solver.max_iterations")],
)
def test_regress_solve_overrides_are_validated_like_the_case_file(kwargs, field):
    with pytest.raises(smartdust.BadInput) as e:
        smartdust.load_case(SPSD1).solve(**kwargs)
    assert e.value.field == field and str(e.value).startswith(field)
