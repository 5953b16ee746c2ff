#!/usr/bin/env python3
"""Symbolic derivation of the costate equations for Sun-pointing smart dust.

Writes `src/ocp/generated.rs` (seed 002, Sections 2-2.4, eqs 1-4 and 16-19).

Requirements: Python 3.11 and sympy 1.14 (`pip install sympy==1.14.0`).

Usage:
    python3 tools/derive_costates.py          # regenerate src/ocp/generated.rs
    python3 tools/derive_costates.py --check  # exit 1 if the committed file is stale

For each dynamics variant (`paper`: eqs 1-4 as printed; `exact`: the exact planar
nu-form with dt/dnu = 1/(h/r^2 - domega/dt)), with state x = [a, e, omega, t],
costates lam = [lam_a, lam_e, lam_omega, lam_t], thrust magnitude A and
H = lam . f (eq 16/17, the lam_ap * 0 term omitted), the script emits

    state_rhs       f
    jac_x           df_i/dx_j
    df_damag        df/dA
    costate_rhs     -dH/dx                      (eq 18)
    h1              dH/dA = lam . df/dA         (S_W = a_pmin (n-1) h1, eq 19)
    dcostate_dx     d(-dH/dx)_i/dx_j
    dcostate_damag  d(-dH/dx)/dA
    dh1_dx          d h1/dx
    dh1_damag       d h1/dA

The formulas are the same as the hand-written `src/model/gauss.rs`. The expression
printer below is our own: every compound operand is parenthesised explicitly (sympy's
`rust_code` has been seen to drop parentheses), integer powers become `powi`.
The integration tests in `tests/costates/` check every function against num-dual
automatic differentiation of `gauss.rs` and against central differences.
"""

from __future__ import annotations

import argparse
import difflib
import os
import pathlib
import sys
import tempfile

# sympy's cse and printing order must not depend on string hashing, so that
# `--check` is reproducible: re-execute with a fixed hash seed.
if os.environ.get("PYTHONHASHSEED") != "0":
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable, *sys.argv])

import sympy as sp  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "src" / "ocp" / "generated.rs"

NU, A_, E_, W_, T_ = sp.symbols("nu a e w t", real=True)
AMAG, MU, OM = sp.symbols("amag mu om", real=True)
LAM = sp.symbols("la le lw lt", real=True)
X = [A_, E_, W_, T_]

# How each symbol is bound in the generated Rust.
BINDINGS = {
    "a": "x[0]",
    "e": "x[1]",
    "w": "x[2]",
    "t": "x[3]",
    "la": "lam[0]",
    "le": "lam[1]",
    "lw": "lam[2]",
    "lt": "lam[3]",
}


def rates(variant: str) -> list[sp.Expr]:
    """d[a, e, omega, t]/dnu, same formulas as src/model/gauss.rs."""
    a, e, w, t = X
    theta = NU + w - OM * t  # eqs (10)-(11)
    ar = -AMAG * sp.cos(theta)
    at = AMAG * sp.sin(theta)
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


# --------------------------------------------------------------------------- printer


def lit(v: sp.Number) -> str:
    """A non-negative f64 literal (exact for integers, p/q for rationals)."""
    if v.is_Integer:
        return f"{int(v)}.0"
    if v.is_Rational:
        return f"({int(v.p)}.0 / {int(v.q)}.0)"
    f = float(v)
    if f == int(f) and abs(f) < 2**53:
        return f"{int(f)}.0"
    return repr(f)


def is_atom_str(e: sp.Expr) -> bool:
    """Printed without surrounding parentheses (a name, a literal or a method call)."""
    if e.is_Symbol:
        return True
    if e.is_Number:
        return bool(e >= 0)
    return isinstance(e, (sp.sin, sp.cos)) or (
        e.is_Pow and (e.exp.is_Integer and e.exp > 0 or e.exp == sp.S.Half)
    )


def wrap(e: sp.Expr) -> str:
    s = rs(e)
    return s if is_atom_str(e) else f"({s})"


def recv(e: sp.Expr) -> str:
    """A method-call receiver; a bare literal gets an `_f64` suffix for type inference."""
    if e.is_Integer and e > 0:
        return f"{int(e)}.0_f64"
    if e.is_Rational and e > 0:
        return f"({int(e.p)}.0_f64 / {int(e.q)}.0)"
    return wrap(e)


def rs(e: sp.Expr) -> str:
    """Rust source for e; every compound operand is parenthesised."""
    if e.is_Symbol:
        return str(e)
    if e.is_Number:
        if e < 0:
            return f"-{lit(-e)}"
        return lit(e)
    if isinstance(e, (sp.sin, sp.cos)):
        return f"{recv(e.args[0])}.{type(e).__name__}()"
    if e.is_Add:
        terms = list(e.args)
        out = ""
        for i, term in enumerate(terms):
            coeff, rest = term.as_coeff_Mul()
            if i > 0 and coeff.is_Number and coeff < 0:
                neg = -term
                out += f" - {wrap(neg)}"
            elif i == 0:
                out += wrap(term)
            else:
                out += f" + {wrap(term)}"
        return out
    if e.is_Mul:
        coeff, rest = e.as_coeff_Mul()
        if coeff.is_Number and coeff < 0:
            return f"-{wrap(-e)}"
        num, den = [], []
        for f in sp.Mul.make_args(e):
            if f.is_Pow and f.exp.is_Number and f.exp < 0:
                den.append(sp.Pow(f.base, -f.exp))
            elif f.is_Rational and not f.is_Integer:
                if f.p != 1:
                    num.append(sp.Integer(f.p))
                den.append(sp.Integer(f.q))
            else:
                num.append(f)
        ns = " * ".join(wrap(f) for f in num) if num else "1.0"
        if not den:
            return ns
        ds = " * ".join(wrap(f) for f in den)
        if len(num) > 1:
            ns = f"({ns})"
        if len(den) > 1:
            ds = f"({ds})"
        return f"{ns} / {ds}"
    if e.is_Pow:
        b, x = e.base, e.exp
        if x == sp.S.Half:
            return f"{recv(b)}.sqrt()"
        if x.is_Integer:
            if x > 0:
                return f"{recv(b)}.powi({int(x)})"
            return f"1.0 / {wrap(sp.Pow(b, -x))}"
        if x.is_Rational and x.q == 2:
            # b^(k/2) = sqrt(b)^k
            k = int(x.p)
            sq = f"{recv(b)}.sqrt()"
            if k > 0:
                return f"{sq}.powi({k})"
            return f"1.0 / {sq}.powi({-k})"
        return f"{recv(b)}.powf({rs(x)})"
    raise TypeError(f"cannot print {type(e)}: {e}")


# ---------------------------------------------------------------------- derivation


def derive(variant: str) -> dict[str, object]:
    f = rates(variant)
    ham = sum(l * fi for l, fi in zip(LAM, f))
    jac = [[sp.diff(fi, xj) for xj in X] for fi in f]
    dfa = [sp.diff(fi, AMAG) for fi in f]
    cos_rhs = [-sum(LAM[i] * jac[i][j] for i in range(4)) for j in range(4)]
    h1 = sum(LAM[i] * dfa[i] for i in range(4))
    return {
        "state_rhs": f,
        "jac_x": jac,
        "df_damag": dfa,
        "costate_rhs": cos_rhs,
        "h1": h1,
        "dcostate_dx": [[sp.diff(ci, xj) for xj in X] for ci in cos_rhs],
        "dcostate_damag": [sp.diff(ci, AMAG) for ci in cos_rhs],
        "dh1_dx": [sp.diff(h1, xj) for xj in X],
        "dh1_damag": sp.diff(h1, AMAG),
        "_ham": ham,
    }


FUNCS = [
    ("state_rhs", "[f64; 4]", "State rates `f = d[a, e, ω, t]/dν` (eqs 1–4)."),
    ("jac_x", "[[f64; 4]; 4]", "State Jacobian `∂f_i/∂x_j` (row `i`)."),
    ("df_damag", "[f64; 4]", "`∂f/∂A`, the thrust-magnitude sensitivity of the rates."),
    (
        "costate_rhs",
        "[f64; 4]",
        "Costate rates `dλ/dν = −∂H/∂x` with `H = λ·f` (eqs 16–18).",
    ),
    (
        "h1",
        "f64",
        "`∂H/∂A = λ·∂f/∂A`; the switching function (eq 19) is `S_W = a_pmin (n−1) h1`\n"
        "/// and `dλ_ap/dν = −(1+τ(n−1)) h1`.",
    ),
    ("dcostate_dx", "[[f64; 4]; 4]", "`∂(−∂H/∂x)_i/∂x_j` (row `i`)."),
    ("dcostate_damag", "[f64; 4]", "`∂(−∂H/∂x)/∂A`."),
    ("dh1_dx", "[f64; 4]", "`∂h1/∂x`."),
    ("dh1_damag", "f64", "`∂h1/∂A = ∂²H/∂A²`."),
]


def flatten(v: object) -> list[sp.Expr]:
    if isinstance(v, list):
        return [y for x in v for y in flatten(x)]
    return [sp.sympify(v)]


def unflatten(strs: list[str], shape: object) -> str:
    if isinstance(shape, list) and shape and isinstance(shape[0], list):
        rows = []
        k = 0
        for row in shape:
            rows.append("[" + ", ".join(strs[k : k + len(row)]) + "]")
            k += len(row)
        return "[\n        " + ",\n        ".join(rows) + ",\n    ]"
    if isinstance(shape, list):
        return "[" + ", ".join(strs) + "]"
    return strs[0]


def emit_fn(name: str, ret: str, doc: str, value: object, uses_lam: bool) -> str:
    exprs = flatten(value)
    # Symbols named x0, x1, ... as in the brief; they do not clash with the array `x`.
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
        ("amag", "f64", "amag" in used),
        ("mu", "f64", "mu" in used),
        ("om", "f64", "om" in used),
    ]
    sig = ", ".join(f"{n if u else '_' + n}: {ty}" for n, ty, u in params)
    lines = [f"/// {doc}", "#[inline]", f"pub fn {name}({sig}) -> {ret} {{"]
    for sym in ["a", "e", "w", "t", "la", "le", "lw", "lt"]:
        if sym in used:
            lines.append(f"    let {sym} = {BINDINGS[sym]};")
    for s, ex in subs:
        lines.append(f"    let {s} = {rs(ex)};")
    lines.append("    " + unflatten([rs(ex) for ex in reduced], value))
    lines.append("}")
    return "\n".join(lines)


HEADER = """\
// @generated by tools/derive_costates.py — do not edit; regenerate with `python3 tools/derive_costates.py`
//! Generated state, costate and switching-function derivatives (seed 002, eqs 1–4, 16–19).
//!
//! State `x = [a, e, ω, t]`, costates `lam = [λ_a, λ_e, λ_ω, λ_t]`, Sun-pointing
//! thrust of magnitude `amag` (`a_r = −A cos θ`, `a_t = A sin θ`, `θ = ν + ω − Ω⊕ t`),
//! gravitational parameter `mu`, apse-line rate `om` (= Ω⊕), Hamiltonian `H = λ·f`.
//! `∂costate_rhs/∂λ = −jac_xᵀ` and `∂h1/∂λ = df_damag` need no separate code.
//! Checked against num-dual and central differences in `tests/costates/`.
"""

MODDOC = {
    "paper": "Eqs (1)–(4) exactly as printed in seed 002 (`Dynamics::Paper`).",
    "exact": "The exact planar ν-form, `dt/dν = 1/(h/r² − dω/dt)` (`Dynamics::Exact`).",
}


def generate() -> str:
    parts = [HEADER]
    for variant in ["paper", "exact"]:
        d = derive(variant)
        fns = [
            emit_fn(name, ret, doc, d[name], uses_lam=name not in LAMLESS)
            for name, ret, doc in FUNCS
        ]
        body = "\n\n".join(fns)
        body = "\n".join(("    " + ln) if ln else ln for ln in body.splitlines())
        parts.append(
            f"\n/// {MODDOC[variant]}\n#[rustfmt::skip]\npub mod {variant} {{\n{body}\n}}\n"
        )
    return "".join(parts)


LAMLESS = {"state_rhs", "jac_x", "df_damag"}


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
            print(f"{OUT} is stale; run python3 tools/derive_costates.py", file=sys.stderr)
            return 1
        print(f"{OUT} is up to date")
        return 0
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
