#!/usr/bin/env python3
"""Symbolic derivation for the attitude-steered ideal solar sail (GeoSail).

Writes `src/ocp/steered_generated.rs` (seed 002, Sections 2-2.2, eqs 1-8 and 16-18, with
the Sun-pointing thrust of eqs 9-11 replaced by an ideal flat sail at cone angle alpha).

Requirements: Python 3.11 and sympy 1.14 (`pip install sympy==1.14.0`).

Usage:
    python3 tools/derive_steered.py          # regenerate src/ocp/steered_generated.rs
    python3 tools/derive_steered.py --check  # exit 1 if the committed file is stale

Thrust model: acceleration a = a_c cos^2(alpha) n, the sail normal n in the orbit plane at
cone angle alpha in [-pi/2, pi/2] from the Sun->sail unit vector
r_sun = cos(phi) i_r + sin(phi) i_t (eq 6), phi = pi - nu + delta - omega (eq 7),
delta = Om t (eq 8). With theta = nu + omega - Om t, phi + alpha = pi - (theta - alpha), so

    a_r = -a_c cos^2(alpha) cos(theta - alpha),  a_t = a_c cos^2(alpha) sin(theta - alpha)

(alpha = 0 is the Sun-pointing sail of eqs 10-11 with A = a_c). For each dynamics
variant (`paper`, `exact`, the same formulas as src/model/gauss.rs and
tools/derive_costates.py), state x = [a, e, omega, t], costates lam and H = lam . f, the
script emits

    state_rhs     f
    jac_x         df_i/dx_j
    df_dac        df/da_c
    hamiltonian   H = lam . f
    costate_rhs   -dH/dx at fixed alpha (eq 18; by the envelope theorem also the costate
                  rates under the optimal alpha, where dH/dalpha = 0)
    h1            dH/da_c = lam . df/da_c
    primer        (dH/da_r, dH/da_t) at the current thrust (thrust-independent for `paper`)
    dh_dalpha     dH/dalpha
    d2h_dalpha2   d^2H/dalpha^2

The expression printer (`rs`) and the array helpers are imported from
tools/derive_costates.py, so both generated files are printed the same way. The
integration tests in `tests/steered/` check every function against num-dual automatic
differentiation of `smartdust::model::rates_rt` and against central differences.
"""

from __future__ import annotations

import argparse
import difflib
import os
import pathlib
import sys
import tempfile

# sympy's cse and printing order must not depend on string hashing (see
# derive_costates.py): re-execute with a fixed hash seed before importing anything.
if os.environ.get("PYTHONHASHSEED") != "0":
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable, *sys.argv])

import sympy as sp  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import derive_costates as dc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "src" / "ocp" / "steered_generated.rs"

NU, MU, OM = dc.NU, dc.MU, dc.OM
X = dc.X
LAM = dc.LAM
AC, ALPHA = sp.symbols("ac alpha", real=True)
AR, AT = sp.symbols("ar at", real=True)


def rates_rt(variant: str, ar: sp.Expr, at: sp.Expr) -> list[sp.Expr]:
    """d[a, e, omega, t]/dnu for given (a_r, a_t): `rates_rt` of src/model/gauss.rs."""
    a, e, _w, _t = X
    s, c = sp.sin(NU), sp.cos(NU)
    one_m_e2 = 1 - e**2
    p = a * one_m_e2  # eq (5)
    r = p / (1 + e * c)  # eq (5)
    r2 = r**2
    h = sp.sqrt(MU * p)
    if variant == "paper":
        da = 2 * p * r2 / (one_m_e2**2 * MU) * (ar * e * s + at * p / r)  # eq (1)
        de = r2 / MU * (ar * s + at * ((r * c + e * r) / p + c))  # eq (2)
        dw = r2 / (e * MU) * (-ar * c + at * s * (r / p + 1))  # eq (3)
        dt = r2 / h * (1 - r2 / (e * MU) * (ar * c - at * s * (r / p + 1)))  # eq (4)
        return [da, de, dw, dt]
    if variant == "exact":
        adot = 2 * a**2 / h * (ar * e * s + at * p / r)
        edot = (ar * p * s + at * ((p + r) * c + r * e)) / h
        wdot = (-ar * p * c + at * (p + r) * s) / (h * e)
        dtdnu = 1 / (h / r2 - wdot)
        return [adot * dtdnu, edot * dtdnu, wdot * dtdnu, dtdnu]
    raise ValueError(variant)


def sail_components() -> tuple[sp.Expr, sp.Expr]:
    """(a_r, a_t) of the ideal sail at cone angle alpha (eqs 6-8)."""
    _a, _e, w, t = X
    theta = NU + w - OM * t  # phi = pi - theta (eqs 7-8)
    k = AC * sp.cos(ALPHA) ** 2
    return -k * sp.cos(theta - ALPHA), k * sp.sin(theta - ALPHA)


def self_check(variant: str, f: list[sp.Expr]) -> None:
    """alpha = 0 must reproduce the Sun-pointing rates of derive_costates.py (A = a_c)."""
    spsd = [g.subs(dc.AMAG, AC) for g in dc.rates(variant)]
    point = {
        NU: sp.Rational(7, 5),
        X[0]: sp.Rational(11, 10),
        X[1]: sp.Rational(3, 10),
        X[2]: sp.Rational(1, 7),
        X[3]: sp.Rational(5, 2),
        AC: sp.Rational(1, 300),
        MU: 1,
        OM: sp.Rational(1, 90),
    }
    for g0, g1 in zip(spsd, f):
        diff = (g1.subs(ALPHA, 0) - g0).subs(point).evalf(30)
        if abs(diff) > 1e-25:
            raise AssertionError(f"{variant}: alpha = 0 differs from the SPSD rates by {diff}")


def derive(variant: str) -> dict[str, object]:
    ar, at = sail_components()
    f_rt = rates_rt(variant, AR, AT)
    thrust = {AR: ar, AT: at}
    f = [fi.subs(thrust) for fi in f_rt]
    self_check(variant, f)
    ham = sum(l * fi for l, fi in zip(LAM, f))
    ham_rt = sum(l * fi for l, fi in zip(LAM, f_rt))
    jac = [[sp.diff(fi, xj) for xj in X] for fi in f]
    dfa = [sp.diff(fi, AC) for fi in f]
    dh_dalpha = sp.diff(ham, ALPHA)
    return {
        "state_rhs": f,
        "jac_x": jac,
        "df_dac": dfa,
        "hamiltonian": ham,
        "costate_rhs": [-sum(LAM[i] * jac[i][j] for i in range(4)) for j in range(4)],
        "h1": sum(LAM[i] * dfa[i] for i in range(4)),
        "primer": [sp.diff(ham_rt, AR).subs(thrust), sp.diff(ham_rt, AT).subs(thrust)],
        "dh_dalpha": dh_dalpha,
        "d2h_dalpha2": sp.diff(dh_dalpha, ALPHA),
    }


FUNCS = [
    ("state_rhs", "[f64; 4]", "State rates `f = d[a, e, ω, t]/dν` (eqs 1–4) under the sail thrust."),
    ("jac_x", "[[f64; 4]; 4]", "State Jacobian `∂f_i/∂x_j` (row `i`) at fixed `α`."),
    ("df_dac", "[f64; 4]", "`∂f/∂a_c`, the characteristic-acceleration sensitivity of the rates."),
    ("hamiltonian", "f64", "`H = λ·f` (eqs 16–17 with the sail thrust)."),
    (
        "costate_rhs",
        "[f64; 4]",
        "Costate rates `dλ/dν = −∂H/∂x` at fixed `α` (eq 18). At the optimal `α`, where\n"
        "/// `∂H/∂α = 0`, these are also the costate rates of the optimally steered sail\n"
        "/// (envelope theorem).",
    ),
    ("h1", "f64", "`∂H/∂a_c = λ·∂f/∂a_c` at fixed `α`."),
    (
        "primer",
        "[f64; 2]",
        "Primer vector `(∂H/∂a_r, ∂H/∂a_t)` at the current thrust.",
    ),
    ("dh_dalpha", "f64", "`∂H/∂α`; zero at the optimal cone angle."),
    ("d2h_dalpha2", "f64", "`∂²H/∂α²`; negative at a maximum of `H` over `α`."),
]

LAMLESS = {"state_rhs", "jac_x", "df_dac"}

PRIMER_DOC = {
    "paper": "/// The paper form is linear in `(a_r, a_t)`, so this does not depend on `ac`, `alpha`.",
    "exact": "/// The exact form depends on the thrust through `dt/dν`; `ac = 0` gives the\n"
    "/// small-thrust limit.",
}


def emit_fn(name: str, ret: str, doc: str, value: object, uses_lam: bool) -> str:
    exprs = dc.flatten(value)
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical")
    used = set()
    for _, ex in subs:
        used |= {str(s) for s in ex.free_symbols}
    for ex in reduced:
        used |= {str(s) for s in ex.free_symbols}
    params = [
        ("nu", "f64", "nu" in used),
        ("x", "&[f64; 4]", bool(used & {"a", "e", "w", "t"})),
    ]
    if uses_lam:
        params.append(("lam", "&[f64; 4]", bool(used & {"la", "le", "lw", "lt"})))
    params += [
        ("ac", "f64", "ac" in used),
        ("alpha", "f64", "alpha" in used),
        ("mu", "f64", "mu" in used),
        ("om", "f64", "om" in used),
    ]
    sig = ", ".join(f"{n if u else '_' + n}: {ty}" for n, ty, u in params)
    lines = [f"/// {doc}", "#[inline]", f"pub fn {name}({sig}) -> {ret} {{"]
    for sym in ["a", "e", "w", "t", "la", "le", "lw", "lt"]:
        if sym in used:
            lines.append(f"    let {sym} = {dc.BINDINGS[sym]};")
    for s, ex in subs:
        lines.append(f"    let {s} = {dc.rs(ex)};")
    lines.append("    " + dc.unflatten([dc.rs(ex) for ex in reduced], value))
    lines.append("}")
    return "\n".join(lines)


HEADER = """\
// @generated by tools/derive_steered.py — do not edit; regenerate with `python3 tools/derive_steered.py`
//! Generated state, costate and cone-angle derivatives of the attitude-steered ideal
//! solar sail (seed 002, eqs 1–8, 16–18, with an ideal flat sail instead of eq 9).
//!
//! State `x = [a, e, ω, t]`, costates `lam = [λ_a, λ_e, λ_ω, λ_t]`, characteristic
//! acceleration `ac`, cone angle `alpha` of the sail normal from the Sun→sail line
//! (eqs 6–8): with `θ = ν + ω − Ω⊕ t`, `a_r = −a_c cos²α cos(θ − α)`,
//! `a_t = a_c cos²α sin(θ − α)`; gravitational parameter `mu`, `om` = Ω⊕, `H = λ·f`.
//! `α = 0` is the Sun-pointing sail of [`crate::ocp::generated`] with `A = a_c`.
//! `∂costate_rhs/∂λ = −jac_xᵀ` and `∂h1/∂λ = df_dac` need no separate code.
//! Checked against num-dual and central differences in `tests/steered/`.
"""

MODDOC = {
    "paper": "Eqs (1)–(4) exactly as printed in seed 002 (`Dynamics::Paper`).",
    "exact": "The exact planar ν-form, `dt/dν = 1/(h/r² − dω/dt)` (`Dynamics::Exact`).",
}


def generate() -> str:
    parts = [HEADER]
    for variant in ["paper", "exact"]:
        d = derive(variant)
        fns = []
        for name, ret, doc in FUNCS:
            if name == "primer":
                doc = doc + "\n" + PRIMER_DOC[variant]
            fns.append(emit_fn(name, ret, doc, d[name], uses_lam=name not in LAMLESS))
        body = "\n\n".join(fns)
        body = "\n".join(("    " + ln) if ln else ln for ln in body.splitlines())
        parts.append(
            f"\n/// {MODDOC[variant]}\n#[rustfmt::skip]\npub mod {variant} {{\n{body}\n}}\n"
        )
    return "".join(parts)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="diff against the committed file")
    args = ap.parse_args()
    text = generate()
    if args.check:
        with tempfile.NamedTemporaryFile("w", suffix=".rs", delete=False) as tmp:
            tmp.write(text)
        old = OUT.read_text() if OUT.exists() else ""
        new = pathlib.Path(tmp.name).read_text()
        os.unlink(tmp.name)
        if old != new:
            diff = difflib.unified_diff(
                old.splitlines(True), new.splitlines(True), str(OUT), "regenerated"
            )
            sys.stdout.writelines(list(diff)[:200])
            print(f"{OUT} is stale; run python3 tools/derive_steered.py", file=sys.stderr)
            return 1
        print(f"{OUT} is up to date")
        return 0
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
