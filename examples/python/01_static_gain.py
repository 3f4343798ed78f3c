"""01 — The open loop's static gain against the closed form.

An actuator pair driven at voltage V bends the beam by the uniform moment J1 V (eq. 20 of
the paper), so a cantilever's tip rotates by phi(L) = J1 V L / EI, whatever the theory.
The state-space model exported for control design (`case.state_space`, modal coordinates,
every mode kept) must have the same static gain D - C A^-1 B from the input `voltage` to
the output `tip_rotation`. This example checks it to 1e-9 with NumPy alone.

Run: python examples/python/01_static_gain.py   (after `pip install ./python`)
"""
import numpy as np
import smartbeam as sb

case = sb.paper_case(set={"tip_mass": None})
loop = case.state_space(loop="open", inputs="voltage", outputs="tip_rotation")
dc_gain = (loop.D - loop.C @ np.linalg.solve(loop.A, loop.B)).item()

section = case.section()
j1 = section.section["actuation_coefficient"]
ei = section.section["bending_stiffness"]
exact = j1 * section.length / ei

error = abs(dc_gain - exact) / abs(exact)
print(f"{len(loop.states)} states; static gain {dc_gain:.9e} rad/V, J1 L/EI = {exact:.9e} rad/V")
print(f"relative error {error:.1e}")
assert error < 1e-9, f"static gain off J1 L / EI by {error:.2e}"
print("OK: the exported model has the closed-form static gain")
