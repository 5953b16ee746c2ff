#!/usr/bin/env python3
"""Derive the closed form of G(e0), eq. (35) of Quarta, Mengali & Niccolai (seed 002).

    G(e) = ∫_0^{2π} (2 − cos²ν + e cos ν) / (1 + e cos ν)³ dν ,   0 ≤ e < 1.

Derivation (checked step by step with sympy below):

1. Substitute u = 1 + e cos ν, i.e. cos ν = (u − 1)/e. The numerator becomes a
   quadratic in u, so the integrand splits into partial fractions
       (2 − cos²ν + e cos ν)/u³ = [ (e² − 1)/u³ + (e² + 2)/u² − 1/u ] / e² .
2. Use the standard integrals I_k(e) = ∫_0^{2π} dν/(1 + e cos ν)^k:
       I_1 = 2π (1 − e²)^{−1/2},
       I_2 = 2π (1 − e²)^{−3/2},
       I_3 =  π (2 + e²) (1 − e²)^{−5/2}.
   (They follow from I_1 by differentiating with respect to a parameter: with
   J(α) = ∫ dν/(α + e cos ν) = 2π/√(α² − e²), I_2 = −J'(1), I_3 = J''(1)/2.)
3. Combine:
       G = [ (e² − 1) I_3 + (e² + 2) I_2 − I_1 ] / e² = 3π (1 − e²)^{−3/2} .
   The 1/e² cancels exactly, so G is smooth at e = 0 with G(0) = 3π
   (directly: ∫ (2 − cos²ν) dν = 4π − π = 3π).

Consequence for eq. (39): (1 − e²)² G = 3π (1 − e²)^{1/2}, so
       a_pmin^(max) = (2/3) Ω⊕ e0 √(μ⊕/a0) / √(1 − e0²) .

Run:  python3 tools/derive_g_closed_form.py   (sympy 1.14). Exits non-zero on failure.
"""
import sys

import sympy as sp


def main() -> int:
    nu = sp.symbols("nu", real=True)
    e = sp.symbols("e", positive=True)
    u = sp.symbols("u", positive=True)
    alpha = sp.symbols("alpha", positive=True)

    # Step 1: partial fractions in u = 1 + e cos(nu).
    c = (u - 1) / e
    numerator_u = sp.expand(2 - c**2 + e * c)
    integrand_u = sp.apart(sp.together(numerator_u / u**3), u)
    expected_split = ((e**2 - 1) / u**3 + (e**2 + 2) / u**2 - 1 / u) / e**2
    assert sp.simplify(integrand_u - expected_split) == 0, integrand_u
    print("partial fractions:", sp.simplify(integrand_u * e**2), "/ e^2")

    # Step 2: I_k from J(alpha) = 2*pi/sqrt(alpha^2 - e^2) (alpha > e).
    J = 2 * sp.pi / sp.sqrt(alpha**2 - e**2)
    I1 = sp.simplify(J.subs(alpha, 1))
    I2 = sp.simplify(-sp.diff(J, alpha).subs(alpha, 1))
    I3 = sp.simplify((sp.diff(J, alpha, 2) / 2).subs(alpha, 1))
    assert sp.simplify(I1 - 2 * sp.pi / sp.sqrt(1 - e**2)) == 0
    assert sp.simplify(I2 - 2 * sp.pi / (1 - e**2) ** sp.Rational(3, 2)) == 0
    assert sp.simplify(I3 - sp.pi * (2 + e**2) / (1 - e**2) ** sp.Rational(5, 2)) == 0
    print("I1 =", I1, "  I2 =", I2, "  I3 =", I3)

    # Step 3: combine.
    G = sp.simplify(((e**2 - 1) * I3 + (e**2 + 2) * I2 - I1) / e**2)
    G_closed = 3 * sp.pi / (1 - e**2) ** sp.Rational(3, 2)
    assert sp.simplify(G - G_closed) == 0, G
    print("G(e) =", G_closed)

    # Independent checks: e = 0 directly, and numerical quadrature at a few e.
    G0 = sp.integrate(2 - sp.cos(nu) ** 2, (nu, 0, 2 * sp.pi))
    assert sp.simplify(G0 - 3 * sp.pi) == 0
    print("G(0) =", G0)
    integrand = (2 - sp.cos(nu) ** 2 + e * sp.cos(nu)) / (1 + e * sp.cos(nu)) ** 3
    for ev in [sp.Rational(1, 10), sp.Rational(12, 34), sp.Rational(9, 10)]:
        num = sp.Integral(integrand.subs(e, ev), (nu, 0, 2 * sp.pi)).evalf(30)
        ref = G_closed.subs(e, ev).evalf(30)
        assert abs(num - ref) < sp.Float("1e-25") * ref, (ev, num, ref)
        print(f"e = {ev}: quadrature {num:.25f}  closed form {ref:.25f}")

    # Consequence for eq. (39).
    a39_factor = sp.simplify((1 - e**2) ** 2 * G_closed)
    print("(1 - e^2)^2 G =", a39_factor)
    return 0


if __name__ == "__main__":
    sys.exit(main())
