"""Python results are the command line's results: the same JSON, the same sweep columns,
the same errors with their keys."""

import csv
import json
import math

import numpy as np
import pytest

import smartbeam as sb


def cli_json(cli, *args):
    return json.loads(cli(*args, "--json").stdout)


@pytest.fixture(scope="module")
def case(root, request):
    import os

    old = os.getcwd()
    os.chdir(root)
    request.addfinalizer(lambda: os.chdir(old))
    return sb.load("cases/paper.toml", set={"beam.aspect_ratio": 12})


SET = ["--set", "beam.aspect_ratio=12"]


def assert_same(ours, theirs):
    """Equal results; the case summaries name where the override came from (the Python
    keyword set= against the CLI's --set), everything else is identical."""
    ours, theirs = dict(ours), dict(theirs)
    ours["case"], theirs["case"] = dict(ours["case"]), dict(theirs["case"])
    assert ours["case"].pop("overrides") == ["set beam.aspect_ratio=12"]
    assert theirs["case"].pop("overrides") == ["--set beam.aspect_ratio=12"]
    assert ours == theirs


def test_section(cli, case):
    assert_same(case.section().as_dict(), cli_json(cli, "section", "cases/paper.toml", *SET))


def test_modal(cli, case):
    assert_same(
        case.modal(6, shapes=False).as_dict(), cli_json(cli, "modal", "cases/paper.toml", *SET)
    )


def test_statics(cli, case):
    ours = case.statics(voltage=100.0).as_dict()
    theirs = cli_json(cli, "static", "cases/paper.toml", *SET, "--voltage", "100")
    assert_same(ours, theirs)
    assert_same(
        case.statics(tip_load=-0.5).as_dict(),
        cli_json(cli, "static", "cases/paper.toml", *SET, "--tip-load", "-0.5"),
    )


def test_simulate(cli, case):
    ours = case.simulate(history=False).as_dict()
    theirs = cli_json(cli, "simulate", "cases/paper.toml", *SET)
    assert "history" not in theirs  # none recorded without --out
    assert_same(ours, theirs)
    assert ours["status"] == "settled"


def test_stability(cli, case):
    assert_same(case.stability().as_dict(), cli_json(cli, "stability", "cases/paper.toml", *SET))


def test_export_files(cli, case, tmp_path):
    npz = tmp_path / "loop.npz"
    cli("export", "cases/paper.toml", *SET, "--loop", "open", "--out", str(npz))
    ours = case.state_space(loop="open")
    data = np.load(npz)
    for name in ["A", "B", "C", "D", "x0"]:
        assert np.array_equal(data[name], getattr(ours, name)), name
    assert list(data["outputs"]) == ours.outputs
    assert list(data["states"]) == ours.states
    assert math.isnan(float(data["gain"]))
    assert json.loads(str(data["case"]))["elements"] == 10
    out = tmp_path / "loop.json"
    cli("export", "cases/paper.toml", *SET, "--format", "json", "--out", str(out))
    loaded = json.loads(out.read_text())
    closed = case.state_space(loop="closed")
    assert np.array_equal(np.array(loaded["A"]), closed.A)
    assert loaded["gain"] == closed.gain
    refused = cli("export", "cases/paper.toml", "--format", "mat", "--out", str(tmp_path / "x.mat"), check=False)
    assert refused.returncode == 2 and "jsondecode" in refused.stderr
    assert not (tmp_path / "x.mat").exists()


def _cell(text):
    if text == "":
        return math.nan
    return float(text)


def test_sweep_columns_equal_sweep_csv(cli, case, tmp_path):
    over = {"beam.aspect_ratio": [5, 12.5, 40], "tip_mass": ["off", "on"]}
    columns = sb.sweep(case, over=over, compare="theory", threads=2)
    cli(
        "sweep", "cases/paper.toml", *SET, "--over", "beam.aspect_ratio=5,12.5,40",
        "--over", "tip_mass=off,on", "--compare", "theory", "--out", str(tmp_path), "--quiet",
    )
    with open(tmp_path / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(columns) == list(rows[0].keys())
    assert all(len(v) == len(rows) for v in columns.values())
    for name, values in columns.items():
        cells = [r[name] for r in rows]
        if values.dtype == float:
            expected = np.array([_cell(c) for c in cells])
            assert np.array_equal(values, expected, equal_nan=True), name
        elif values.dtype == bool:
            assert [str(v).lower() for v in values] == cells, name
        else:
            assert [("" if v is None else v) for v in values] == cells, name


def test_sweep_is_a_dataframe_source(case):
    pandas = pytest.importorskip("pandas")
    frame = pandas.DataFrame(sb.sweep(case, over={"beam.aspect_ratio": np.arange(8, 10.5, 1.0)}))
    assert list(frame["beam.aspect_ratio"]) == [8.0, 9.0, 10.0]
    assert (frame["status"] == "ok").all()


def test_errors_carry_key_line_and_rule(tmp_path):
    bad = tmp_path / "bad.toml"
    source = open(_paper_path()).read().replace("elements = 10", "elements = 0")
    assert "elements = 0" in source
    bad.write_text(source)
    with pytest.raises(sb.InputError) as error:
        sb.load(bad)
    e = error.value
    assert isinstance(e, ValueError)
    assert e.key == "beam.elements"
    line = [i for i, l in enumerate(source.splitlines(), 1) if l.startswith("elements = 0")][0]
    assert e.line == line and e.column == 12
    assert "at least 1" in e.rule
    assert e.file == str(bad)


def test_override_errors_name_the_override():
    with pytest.raises(sb.InputError) as error:
        sb.paper_case(set={"beam.elements": 0})
    assert error.value.key == "beam.elements"
    assert "set beam.elements=0" in str(error.value)
    with pytest.raises(sb.InputError) as error:
        sb.paper_case(set={"beam.no_such_key": 1})
    assert "no_such_key" in str(error.value)


def test_unknown_signal_and_bad_loop():
    case = sb.paper_case()
    with pytest.raises(sb.InputError, match="unknown signal"):
        case.state_space(outputs=["tip_velocity"])
    with pytest.raises(sb.InputError) as error:
        case.state_space(loop="half-open")
    assert error.value.key == "loop"
    with pytest.raises(sb.InputError):
        case.statics()


def _paper_path():
    import pathlib

    return pathlib.Path(__file__).resolve().parents[2] / "cases" / "paper.toml"


def test_from_dict_equals_the_file():
    tomllib = pytest.importorskip("tomllib")
    tables = tomllib.loads(_paper_path().read_text())
    built = sb.from_dict(tables, set={"beam.elements": 8})
    loaded = sb.load(_paper_path(), set={"beam.elements": 8})
    a, b = built.stability().as_dict(), loaded.stability().as_dict()
    assert a["eigenvalues"] == b["eigenvalues"]
    assert a["case"]["fingerprint"] == b["case"]["fingerprint"]


def test_results_describe_themselves():
    run = sb.paper_case(set={"tip_mass": None}).simulate()
    case = run.case
    assert case["tip_mass"] is None
    assert [layer["material"] for layer in case["stack"]] == ["PVF2", "PZT", "Al", "PZT", "PVF2"]
    assert case["gain"] == {"calibrated": {"voltage_limit": 500.0}}
    assert case["initial_tip_deflection_ratio"] == 0.05
    assert case["elements"] == 10
    assert run.status == "settled" and run.stable
    assert len(run.history) == len(run.history.voltage) == run.history.sensor_voltages.shape[1]
    assert np.max(np.abs(run.history.voltage)) <= run.peak_voltage * (1 + 1e-9)


def test_numpy_values_and_none_in_dicts():
    """NumPy scalars in overrides and sweep axes, None as an absent key in from_dict."""
    a = sb.paper_case(set={"beam.aspect_ratio": np.float64(9.5), "beam.elements": np.int64(6)})
    assert a.summary()["aspect_ratio"] == 9.5 and a.summary()["elements"] == 6
    columns = sb.sweep(a, over={"beam.aspect_ratio": [np.float64(8.0), np.float64(9.0)]})
    assert list(columns["beam.aspect_ratio"]) == [8.0, 9.0]
    tomllib = pytest.importorskip("tomllib")
    tables = tomllib.loads(_paper_path().read_text())
    tables["tip_mass"] = None
    assert sb.from_dict(tables).summary()["tip_mass"] is None


def test_from_dict_errors_carry_no_line_of_a_file_the_user_never_saw():
    tomllib = pytest.importorskip("tomllib")
    tables = tomllib.loads(_paper_path().read_text())
    tables["laminate"]["layers"][2]["thickness"] = -1e-3
    with pytest.raises(sb.InputError) as error:
        sb.from_dict(tables)
    assert error.value.key == "laminate.layers[2].thickness"
    assert error.value.line is None and error.value.column is None


def test_limits_can_be_set_from_python():
    case = sb.paper_case(set={"beam.elements": 400})
    with pytest.raises(sb.InputError, match="memory"):
        case.with_limits(memory="1M").modal()
    assert len(case.with_limits(memory="8G").modal(2, shapes=False).frequencies_hz) == 2


def test_result_arrays_are_read_only():
    case = sb.paper_case()
    for array in [case.modal(2).deflection, case.stability().eigenvalues, case.simulate().history.t]:
        with pytest.raises(ValueError):
            array[0] = 1
    assert "A" not in case.state_space().as_dict()
