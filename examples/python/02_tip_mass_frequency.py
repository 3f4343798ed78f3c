"""02 — A cantilever with a tip mass against its exact frequency equation.

An Euler-Bernoulli cantilever (bending stiffness EI, mass per length I1, length L) carrying
a point mass M at its tip vibrates at omega = lam^2 sqrt(EI / (I1 L^4)), where lam solves
    1 + cos(lam) cosh(lam) + mu lam (cos(lam) sinh(lam) - sin(lam) cosh(lam)) = 0,
with mu = M / (I1 L) the mass ratio. For mu = 1 the first root is lam^2 = 1.557298.
Here the paper's laminate carries an explicit tip body of exactly its own mass (40
elements); the first FE frequency is checked against the root (found by scipy) to 1e-6.

Run: python examples/python/02_tip_mass_frequency.py
"""
import numpy as np
from scipy.optimize import brentq
import smartbeam as sb

bare = sb.paper_case(set={"beam.theory": "euler-bernoulli", "tip_mass": None, "beam.elements": 40})
section = bare.section()
ei, i1, length = section.section["bending_stiffness"], section.section["mass_per_length"], section.length

mu = 1.0
case = bare.with_set({"tip_mass.mass": mu * i1 * length})  # offset 0, rotary inertia 0
f_fe = case.modal(modes=1, shapes=False).frequencies_hz[0]

def frequency_equation(lam):
    return 1 + np.cos(lam) * np.cosh(lam) + mu * lam * (np.cos(lam) * np.sinh(lam) - np.sin(lam) * np.cosh(lam))

lam = brentq(frequency_equation, 0.5, 1.8)
f_exact = lam**2 * np.sqrt(ei / (i1 * length**4)) / (2 * np.pi)
error = abs(f_fe - f_exact) / f_exact
print(f"lam^2 = {lam**2:.6f}; FE {f_fe:.3f} Hz, exact {f_exact:.3f} Hz, relative error {error:.1e}")
assert abs(lam**2 - 1.557298) < 1e-6
assert error < 1e-6, f"first frequency off the frequency equation by {error:.2e}"
print("OK: the tip-mass cantilever matches its frequency equation")
