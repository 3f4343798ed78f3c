"""03 — The calibrated settling time, confirmed by a matrix exponential.

`case.simulate()` calibrates the paper's rate feedback V = -G J1 dphi(L)/dt to a 500 V peak
and finds the 2 % settling time t_s of the exact response: after t_s the tip stays inside
|W(L, t)| <= 0.02 |W(L, 0)|, and at t_s it is on the band's edge. An independent route:
export the same closed loop (x' = A x, x(0) = x0, W(L) = C x) and evaluate
W(L, t) = C expm(A t) x0 with SciPy. At t_s it must equal 2 % of W(L, 0) (to 1e-6), and on
a fine grid after t_s it must stay inside the band.

Run: python examples/python/03_settling_from_state_space.py
"""
import numpy as np
from scipy.linalg import expm
import smartbeam as sb

case = sb.paper_case()
run = case.simulate(history=False)
ts = run.settling_time
print(f"G = {run.gain:.1f}, peak {run.peak_voltage:.6f} V, settling time {ts:.6f} s")

loop = case.state_space(loop="closed", outputs="tip_deflection")
A, C, x0 = loop.A, loop.C[0], loop.x0
w0 = C @ x0
band = 0.02 * abs(w0)
w_ts = C @ expm(A * ts) @ x0
edge = abs(abs(w_ts) - band) / band
print(f"W(L,0) = {w0:.6e} m; |W(L, t_s)| / band = {abs(w_ts) / band:.9f}")

step = expm(A * (ts / 4000))  # after t_s: 4000 points over another t_s
x, inside = expm(A * ts) @ x0, True
for _ in range(4000):
    x = step @ x
    inside &= abs(C @ x) <= band * (1 + 1e-9)
assert abs(run.peak_voltage - 500) < 1e-6 * 500
assert edge < 1e-6, f"W(L, t_s) is {edge:.2e} off the band's edge"
assert inside, "the response leaves the band after the settling time"
print("OK: the exported loop is on the 2 % band's edge at t_s and inside it afterwards")
