"""00 — Quick start (the README's Python example).

The paper's beam without its tip mass: the static tip deflection under a 1 N tip force,
checked against the Timoshenko closed form P L^3/(3 EI) + P L/kGA, then the closed loop
under rate feedback with the gain calibrated to a 500 V peak, and its 2 % settling time.
`python/tests/test_docs.py` checks that the README shows exactly this code.

Run: python examples/python/00_quickstart.py   (after `pip install ./python`)
"""
import smartbeam as sb

case = sb.paper_case(set={"tip_mass": None})  # or sb.load("my_beam.toml")
s = case.section()
ei, kga, l = s.section["bending_stiffness"], s.section["shear_stiffness"], s.length
w = case.statics(tip_load=1.0).tip_deflection
exact = l**3 / (3 * ei) + l / kga  # Timoshenko cantilever, P = 1 N
assert abs(w - exact) < 1e-10 * exact, (w, exact)
run = case.simulate()  # rate feedback, gain calibrated to a 500 V peak
print(f"W(L) = {w:.4e} m/N; G = {run.gain:.1f}, peak {run.peak_voltage:.1f} V, settles in {run.settling_time:.4f} s")
print("OK: tip deflection equals the closed form")
