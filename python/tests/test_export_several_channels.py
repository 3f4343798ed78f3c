"""The state-space export of a beam of several channels as a MIMO python-control model:
named inputs and outputs, python-control's own feedback() with the diagonal of channel
gains against the exported closed loop, and the DC gain against smartbeam's statics (an
independent static solve K^-1 f, no modes)."""

import pathlib

import numpy as np
import pytest

import smartbeam as sb

control = pytest.importorskip("control")

ROOT = pathlib.Path(__file__).resolve().parents[2]
GAINS = [2500.0, 700.0]
INPUTS = ["voltage_1", "voltage_2", "tip_load"]
OUTPUTS = [
    "tip_deflection",
    "tip_rotation",
    "sensor1_charge_1",
    "sensor1_voltage_1",
    "sensor2_charge_1",
    "sensor2_voltage_1",
    "sensor1_charge_2",
    "sensor1_voltage_2",
    "sensor2_charge_2",
    "sensor2_voltage_2",
    "feedback_rate_1",
    "feedback_rate_2",
    "voltage_1",
    "voltage_2",
]


@pytest.fixture(scope="module", params=["timoshenko", "euler-bernoulli"])
def case(request):
    theory = request.param
    return sb.load(
        ROOT / "cases" / "two-channel.toml",
        set={"control.gain": GAINS, "beam.theory": theory, "control.law": theory},
    )


def test_named_mimo_model(case):
    for loop in ["open", "closed"]:
        system = case.state_space(loop=loop)
        ss = system.to_control()
        assert (ss.ninputs, ss.noutputs) == (3, 14)
        assert ss.input_labels == INPUTS
        assert ss.output_labels == OUTPUTS
        assert system.channels == ["root", "outer"]
    closed = case.state_space(loop="closed")
    assert closed.channel_gains == pytest.approx(GAINS, rel=1e-14)
    assert case.state_space(loop="open").channel_gains == []
    # One channel keeps its names.
    one = sb.paper_case().state_space(loop="open").to_control()
    assert one.input_labels == ["voltage", "tip_load"]
    assert "feedback_rate" in one.output_labels


@pytest.mark.parametrize("coordinates", ["modal", "physical"])
def test_feedback_with_diagonal_gains_is_the_exported_closed_loop(case, coordinates):
    """control.feedback(open, diag(G_j)) from the voltages to the feedback rates has the
    poles of the exported closed loop (V_j = -G_j y_j + v_j)."""
    open_loop = case.state_space(
        loop="open",
        inputs=["voltage_1", "voltage_2"],
        outputs=["feedback_rate_1", "feedback_rate_2"],
        coordinates=coordinates,
    ).to_control()
    looped = control.feedback(open_loop, np.diag(GAINS))
    closed = case.state_space(loop="closed", coordinates=coordinates)
    lp = np.sort_complex(control.poles(looped))
    cp = np.sort_complex(control.poles(closed.to_control()))
    assert len(lp) == len(cp)
    error = np.max(np.abs(lp - cp) / np.abs(cp))
    print(f"{coordinates}: poles of feedback(open, diag G) against the closed loop {error:.2e}")
    assert error < 1e-7
    # The whole closed loop: feedback over the full MIMO model, every input and output.
    full = case.state_space(loop="open", coordinates=coordinates)
    k = np.zeros((len(full.inputs), len(full.outputs)))
    for j, g in enumerate(GAINS):
        k[full.inputs.index(f"voltage_{j + 1}"), full.outputs.index(f"feedback_rate_{j + 1}")] = g
    whole = control.feedback(full.to_control(), k)
    scale = np.max(np.abs(closed.A))
    assert np.max(np.abs(whole.A - closed.A)) <= 1e-12 * scale
    assert np.max(np.abs(whole.C - closed.C)) <= 1e-12 * np.max(np.abs(closed.C))
    assert np.array_equal(whole.B, closed.B) and np.array_equal(whole.D, closed.D)


@pytest.mark.parametrize("coordinates", ["modal", "physical"])
def test_dc_gain_of_each_voltage_is_the_static_solution(case, coordinates):
    system = case.state_space(loop="open", coordinates=coordinates)
    dc = system.C @ np.linalg.solve(-system.A, system.B) + system.D
    out, inp = system.outputs.index, system.inputs.index
    for j in range(2):
        volts = [0.0, 0.0]
        volts[j] = 1.0
        statics = case.statics(voltage=volts)
        u = inp(f"voltage_{j + 1}")
        assert dc[out("tip_deflection"), u] == pytest.approx(statics.tip_deflection, rel=1e-9)
        assert dc[out("tip_rotation"), u] == pytest.approx(statics.tip_rotation, rel=1e-9)
        charges = [q for c in statics.channels for q in c["sensor_charges"]]
        scale = max(abs(q) for q in charges)
        for k, channel in enumerate(statics.channels):
            for s, q in enumerate(channel["sensor_charges"]):
                got = dc[out(f"sensor{s + 1}_charge_{k + 1}"), u]
                assert abs(got - q) <= 1e-9 * scale
        assert dc[out(f"voltage_{j + 1}"), u] == 1.0
