"""Segmented beams from Python: per-channel voltages and point loads give the command
line's numbers, and superpose as linear statics must."""

import json

import numpy as np
import pytest

import smartbeam as sb


@pytest.fixture(scope="module")
def two_channel(root, request):
    import os

    old = os.getcwd()
    os.chdir(root)
    request.addfinalizer(lambda: os.chdir(old))
    return sb.load("cases/two-channel.toml")


def cli_result(cli, *args):
    data = json.loads(cli(*args, "--json").stdout)
    data.pop("case")
    return data


def ours(result):
    data = dict(result.as_dict())
    data.pop("case")
    return data


def test_channel_voltages_match_the_cli(cli, two_channel):
    assert ours(two_channel.statics(voltage=[100.0, -50.0])) == cli_result(
        cli, "static", "cases/two-channel.toml", "--voltage", "1=100,2=-50"
    )
    # By name, the unnamed channel at 0 V.
    assert ours(two_channel.statics(voltage=[0.0, 100.0])) == cli_result(
        cli, "static", "cases/two-channel.toml", "--voltage", "outer=100"
    )


def test_point_load_matches_the_cli(cli, two_channel):
    assert ours(two_channel.statics(force=1.0, position=0.5)) == cli_result(
        cli, "static", "cases/two-channel.toml", "--load", "position=0.5,P=1"
    )


def test_channels_superpose(two_channel):
    both = two_channel.statics(voltage=100.0).as_dict()
    one = two_channel.statics(voltage=[100.0, 0.0]).as_dict()
    two = two_channel.statics(voltage=[0.0, 100.0]).as_dict()
    for key in ("tip_deflection", "tip_rotation"):
        assert both[key] == pytest.approx(one[key] + two[key], rel=1e-12)
    # A patch's moment bends only the patch: its rotation difference does not depend on
    # the other channel's voltage.
    assert both["channels"][0]["rotation_difference"] == pytest.approx(
        one["channels"][0]["rotation_difference"], rel=1e-12
    )
    scale = abs(both["channels"][0]["rotation_difference"])
    assert abs(two["channels"][0]["rotation_difference"]) <= 1e-12 * scale


def test_bad_channel_voltages_are_input_errors(two_channel):
    with pytest.raises(sb.InputError, match="2 channels"):
        two_channel.statics(voltage=[1.0, 2.0, 3.0])
    with pytest.raises(sb.InputError, match="position"):
        two_channel.statics(force=1.0)


def test_several_channels_run_the_closed_loop_as_the_cli(cli, two_channel):
    ours = two_channel.simulate(history=False).as_dict()
    theirs = json.loads(cli("simulate", "cases/two-channel.toml", "--json").stdout)
    ours.pop("case"), theirs.pop("case")
    ours.pop("history", None), theirs.pop("history", None)
    assert ours == theirs
    assert ours["peak_voltage_channel"] in (1, 2)
    assert ours["peak_voltage"] == pytest.approx(500.0, rel=1e-6)


def test_the_history_of_several_channels_has_every_channel(two_channel):
    run = two_channel.simulate()
    h = run.history
    assert h.channel_voltages.shape == (2, len(h))
    np.testing.assert_array_equal(h.channel_voltages[0], h.voltage)
    assert list(h.sensor_channels) == [1, 1, 2, 2]
    assert h.sensor_voltages.shape == (4, len(h))
    peaks = np.max(np.abs(h.channel_voltages), axis=1)
    assert np.max(peaks) <= run.peak_voltage * (1 + 1e-9)
    assert peaks[1] > 0.01 * peaks[0]
    one = sb.paper_case().simulate().history
    assert one.channel_voltages.shape == (1, len(one))
    assert list(one.sensor_channels) == [1] * one.sensor_voltages.shape[0]


def test_per_channel_calibration_puts_every_channel_at_the_limit(cli):
    case = sb.load("cases/two-channel.toml", set={"control.calibrate": "per-channel"})
    run = case.simulate(history=False)
    assert len(run.channel_gains) == 2
    assert run.channel_gains[0] != run.channel_gains[1]
    for peak in run.channel_peak_voltages:
        assert peak == pytest.approx(500.0, rel=1e-7)
    theirs = json.loads(
        cli(
            "simulate",
            "cases/two-channel.toml",
            "--set",
            "control.calibrate=per-channel",
            "--json",
        ).stdout
    )
    assert theirs["channel_gains"] == run.channel_gains
    # The export and stability use the same channel gains.
    assert case.state_space(loop="closed").channel_gains == run.channel_gains
    assert case.stability().gain == pytest.approx(max(run.channel_gains), rel=0)


def test_statics_voltages_by_channel_name_or_number(cli, two_channel):
    by_name = two_channel.statics(voltage={"outer": 100.0, 1: -50.0}).as_dict()
    by_list = two_channel.statics(voltage=[-50.0, 100.0]).as_dict()
    theirs = json.loads(
        cli("static", "cases/two-channel.toml", "--voltage", "outer=100,1=-50", "--json").stdout
    )
    by_name.pop("case"), by_list.pop("case"), theirs.pop("case")
    assert by_name == by_list == theirs
    with pytest.raises(sb.InputError, match="no channel `middle`"):
        two_channel.statics(voltage={"middle": 1.0})
