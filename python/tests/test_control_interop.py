"""The exported state-space models against python-control and against independent facts:
python-control's own simulation, eigenvalues and feedback(), and the static solution."""

import numpy as np
import pytest

import smartbeam as sb

control = pytest.importorskip("control")


@pytest.fixture(scope="module")
def case():
    return sb.paper_case()


@pytest.fixture(scope="module")
def closed(case):
    return case.state_space(loop="closed")


@pytest.fixture(scope="module")
def run(case):
    return case.simulate()


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"tip_mass": None, "beam.aspect_ratio": 5},
        {"beam.theory": "euler-bernoulli", "beam.elements": 6},
        {"damping.modal_ratio": 0.01, "control.bandwidth": 20e3},
    ],
    ids=["paper", "short-bare", "euler-bernoulli", "damped-amplifier"],
)
def test_initial_response_equals_exact_response(overrides):
    """python-control's initial_response of the exported closed loop from x0 equals
    smartbeam's exact response at the same times, to 1e-8 of W(L,0)."""
    case = sb.paper_case(set=overrides)
    run = case.simulate()
    system = case.state_space(loop="closed")
    # The history is on one time grid (i * output_step, up to its last grid point), so
    # python-control takes it as it is.
    t = run.history.t
    n = len(t)
    assert n > 1000
    # Exactly the grid i * step (the differences carry the rounding of t, ~ε t / step).
    assert np.array_equal(t, np.arange(n) * t[1])
    response = control.initial_response(system.to_control(), T=t, X0=system.x0)
    outputs = system.outputs
    w = response.outputs[outputs.index("tip_deflection")]
    w0 = run.initial_tip_deflection
    assert abs(w[0] - w0) <= 1e-12 * abs(w0)
    error = np.max(np.abs(w - run.history.tip_deflection[:n])) / abs(w0)
    assert error < 1e-8, f"tip deflection differs by {error:.3e} of W(L,0)"
    v = response.outputs[outputs.index("voltage")]
    verror = np.max(np.abs(v - run.history.voltage[:n])) / run.peak_voltage
    assert verror < 1e-8, f"voltage differs by {verror:.3e} of the peak"
    phi = response.outputs[outputs.index("tip_rotation")]
    scale = np.max(np.abs(run.history.tip_rotation))
    assert np.max(np.abs(phi - run.history.tip_rotation[:n])) < 1e-8 * scale


def test_poles_equal_stability_eigenvalues(case, closed):
    stability = case.stability()
    poles = control.poles(closed.to_control())
    ours = stability.eigenvalues
    assert len(poles) == len(ours)
    key = lambda z: (round(z.imag, 3), z.real)  # noqa: E731
    for p, q in zip(sorted(poles, key=key), sorted(ours, key=key)):
        assert abs(p - q) <= 1e-8 * abs(q), f"pole {p} against {q}"
    assert stability.gain == pytest.approx(closed.gain, rel=0, abs=0)


def test_feedback_of_open_loop_reproduces_closed_loop(case, closed):
    open_loop = case.state_space(loop="open")
    gain = closed.gain
    k = np.zeros((len(open_loop.inputs), len(open_loop.outputs)))
    k[open_loop.inputs.index("voltage"), open_loop.outputs.index("feedback_rate")] = gain
    looped = control.feedback(open_loop.to_control(), k)
    scale = np.max(np.abs(closed.A))
    assert np.max(np.abs(looped.A - closed.A)) <= 1e-12 * scale
    assert np.max(np.abs(looped.B - closed.B)) <= 1e-12 * np.max(np.abs(closed.B))
    lp = np.sort_complex(control.poles(looped))
    cp = np.sort_complex(control.poles(closed.to_control()))
    assert np.max(np.abs(lp - cp) / np.abs(cp)) < 1e-9


@pytest.mark.parametrize("coordinates", ["modal", "physical"])
@pytest.mark.parametrize("theory", ["timoshenko", "euler-bernoulli"])
def test_static_gain_equals_static_solution(coordinates, theory):
    """The open loop's DC gain C(-A)^-1 B + D is the static solution K^-1 f (solved by
    smartbeam's statics, independently of the modes)."""
    case = sb.paper_case(set={"beam.theory": theory})
    system = case.state_space(loop="open", coordinates=coordinates)
    dc = system.C @ np.linalg.solve(-system.A, system.B) + system.D
    out, inp = system.outputs.index, system.inputs.index
    by_voltage = case.statics(voltage=1.0)
    by_load = case.statics(tip_load=1.0)
    for name, expected in [
        ("tip_deflection", by_voltage.tip_deflection),
        ("tip_rotation", by_voltage.tip_rotation),
        ("sensor1_charge", by_voltage.sensor_charges[0]),
        ("sensor1_voltage", by_voltage.sensor_voltages[0]),
    ]:
        assert dc[out(name), inp("voltage")] == pytest.approx(expected, rel=1e-9)
    assert dc[out("tip_deflection"), inp("tip_load")] == pytest.approx(
        by_load.tip_deflection, rel=1e-9
    )


def test_physical_coordinates_are_the_same_system(case):
    modal = case.state_space(loop="closed")
    physical = case.state_space(loop="closed", coordinates="physical")
    assert physical.states[:2] == ["W1", "phi1"]
    pm = np.sort_complex(np.linalg.eigvals(modal.A))
    pp = np.sort_complex(np.linalg.eigvals(physical.A))
    assert np.max(np.abs(pm - pp) / np.abs(pm)) < 1e-7
    # the initial state: the tip-load static shape, W(L,0) = ratio L, at rest
    summary = case.summary()
    w0 = physical.C[physical.outputs.index("tip_deflection")] @ physical.x0
    assert w0 == pytest.approx(summary["initial_tip_deflection_ratio"] * summary["length"], rel=1e-10)
    n = len(physical.states) // 2
    assert np.all(physical.x0[n:] == 0)
    # the top-left blocks of the physical A: [0, I]
    assert np.allclose(physical.A[:n, :n], 0, atol=1e-6 * np.max(np.abs(physical.A)))
    assert np.allclose(physical.A[:n, n:], np.eye(n), atol=1e-9)


def test_bode_in_five_lines():
    """The Bode-plot lines of docs/how-to/python-api.md: the sensor-to-actuator loop."""
    import matplotlib

    matplotlib.use("Agg")
    loop = sb.paper_case().state_space(loop="open", inputs="voltage", outputs="sensor2_voltage")
    response = control.frequency_response(loop.to_control(), np.logspace(2, 6, 400))
    control.bode_plot(response)
    assert np.all(np.isfinite(response.magnitude))
    # resonances of the open loop: the plant's natural frequencies
    f1 = sb.paper_case().modal(1, shapes=False).frequencies_hz[0]
    peak = response.omega[np.argmax(np.squeeze(response.magnitude))] / (2 * np.pi)
    assert peak == pytest.approx(f1, rel=0.02)


def test_to_control_without_control_says_how_to_install(case, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.raises(ImportError, match="pip install control"):
        case.state_space(loop="open").to_control()


def test_saturated_closed_loop_is_refused():
    case = sb.paper_case(set={"control.gain": 1000, "control.voltage_limit": 200, "control.saturate": True})
    with pytest.raises(sb.InputError) as error:
        case.state_space(loop="closed")
    assert error.value.key == "control.saturate"
    assert case.state_space(loop="open").A.shape[0] == 40
