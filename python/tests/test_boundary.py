"""Every argument is checked at the package's boundary (issue 21, item 6).

A wrong type is exactly a ``TypeError``, a wrong value exactly a ``smartbeam.InputError``,
each with a message that names the argument; no internal exception (AttributeError,
OverflowError, KeyError, IndexError, a bare ValueError or RuntimeError, pyo3's
PanicException) reaches the caller. The valid edges (NumPy scalars, an int where a float
is asked, a ``pathlib.Path``) still work.
"""

import math
import pathlib

import numpy as np
import pytest

import smartbeam as sb

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = ROOT / "cases" / "paper.toml"
TWO = ROOT / "cases" / "two-channel.toml"
NAN, INF = math.nan, math.inf

T = TypeError
E = sb.InputError


@pytest.fixture(scope="module")
def case():
    return sb.paper_case(set={"beam.elements": 4})


@pytest.fixture(scope="module")
def two():
    return sb.load(TWO)


def small_tables():
    import tomllib

    tables = tomllib.loads(PAPER.read_text())
    tables["beam"]["elements"] = 4
    return tables


def garbage(d):
    bad = d / "garbage.toml"
    bad.write_text("this is [[[ not a case")
    return bad


def with_beam(**beam):
    tables = small_tables()
    tables["beam"].update(beam)
    return tables


# The public API and, for each argument, what it takes (the docstrings say the same):
# 17 callables, 31 arguments. test_the_inventory_is_the_api keeps it true.
INVENTORY = {
    "load": {"path": "str | os.PathLike of an existing file", "set": "None | dict str -> override"},
    "paper_case": {"set": "None | dict str -> override"},
    "from_toml": {"text": "str", "name": "non-empty str", "set": "None | dict"},
    "from_dict": {"tables": "dict of str keys, finite plain values", "name": "non-empty str", "set": "None | dict"},
    "sweep": {
        "case": "Case",
        "over": "non-empty dict str -> text | number | 1-D values",
        "compare": "None | 'theory'",
        "threads": "None | int in [1, 1024]",
    },
    "Case": {"native": "refused: a Case comes from load/paper_case/from_*"},
    "Case.summary": {},
    "Case.with_set": {"set": "dict str -> override"},
    "Case.with_limits": {
        "memory": "None | int >= 1 | size text",
        "time": "None | number > 0 (s)",
        "output": "None | int >= 1 | size text",
    },
    "Case.section": {},
    "Case.modal": {"modes": "int >= 1", "shapes": "bool"},
    "Case.statics": {
        "tip_load": "None | finite number (N)",
        "voltage": "None | finite number | sequence of them | dict channel (int >= 1 or name) -> number",
        "force": "None | finite number (N), with x or position",
        "x": "None | number, 0 < x <= L (m)",
        "position": "None | number, 0 < position <= 1",
    },
    "Case.simulate": {"history": "bool"},
    "Case.stability": {},
    "Case.state_space": {
        "loop": "'open' | 'closed'",
        "inputs": "None | name | non-empty sequence of names",
        "outputs": "None | name | non-empty sequence of names",
        "coordinates": "'modal' | 'physical'",
    },
    "StateSpace.to_control": {"name": "None | non-empty str"},
    "Result.as_dict": {},
}

# (id, call(case, two, tmp_path), the exception, words its message must contain)
HOSTILE = [
    # load(path, set)
    ("load-None", lambda c, w, d: sb.load(None), T, "path"),
    ("load-int", lambda c, w, d: sb.load(3), T, "path"),
    ("load-bytes", lambda c, w, d: sb.load(bytes(PAPER)), T, "path"),
    ("load-list", lambda c, w, d: sb.load([str(PAPER)]), T, "path"),
    ("load-empty", lambda c, w, d: sb.load(""), E, "path"),
    ("load-missing", lambda c, w, d: sb.load(d / "no-such.toml"), E, "no such file"),
    ("load-directory", lambda c, w, d: sb.load(d), E, "directory"),
    ("load-garbage", lambda c, w, d: sb.load(garbage(d)), E, "garbage.toml"),
    ("load-set-list", lambda c, w, d: sb.load(PAPER, set=[("beam.elements", 4)]), T, "set"),
    ("load-set-str", lambda c, w, d: sb.load(PAPER, set="beam.elements=4"), T, "set"),
    # paper_case(set): keys and values of the overrides
    ("set-int-key", lambda c, w, d: sb.paper_case(set={1: 2}), T, "set"),
    ("set-tuple-key", lambda c, w, d: sb.paper_case(set={("beam", "elements"): 4}), T, "set"),
    ("set-empty-key", lambda c, w, d: sb.paper_case(set={"": 1}), E, "set"),
    ("set-unknown-key", lambda c, w, d: sb.paper_case(set={"beam.no_such_key": 1}), E, "no_such_key"),
    ("set-dict-value", lambda c, w, d: sb.paper_case(set={"beam.elements": {"n": 4}}), T, "beam.elements"),
    ("set-object-value", lambda c, w, d: sb.paper_case(set={"beam.elements": object()}), T, "beam.elements"),
    ("set-complex-value", lambda c, w, d: sb.paper_case(set={"beam.aspect_ratio": 1j}), T, "aspect_ratio"),
    ("set-nan", lambda c, w, d: sb.paper_case(set={"beam.aspect_ratio": NAN}), E, "finite"),
    ("set-inf", lambda c, w, d: sb.paper_case(set={"beam.aspect_ratio": INF}), E, "finite"),
    ("set-np-nan", lambda c, w, d: sb.paper_case(set={"beam.aspect_ratio": np.float64("nan")}), E, "aspect_ratio"),
    ("set-huge-int", lambda c, w, d: sb.paper_case(set={"beam.elements": 2**70}), E, "beam.elements"),
    ("set-str-for-int", lambda c, w, d: sb.paper_case(set={"beam.elements": "four"}), E, "beam.elements"),
    ("set-float-for-int", lambda c, w, d: sb.paper_case(set={"beam.elements": 4.5}), E, "beam.elements"),
    ("set-negative-count", lambda c, w, d: sb.paper_case(set={"beam.elements": -3}), E, "beam.elements"),
    ("set-bad-theory", lambda c, w, d: sb.paper_case(set={"beam.theory": "newtonian"}), E, "beam.theory"),
    ("set-theory-int", lambda c, w, d: sb.paper_case(set={"beam.theory": 1}), E, "beam.theory"),
    ("set-negative-length", lambda c, w, d: sb.paper_case(set={"beam.aspect_ratio": -10}), E, "aspect_ratio"),
    ("set-list-with-object", lambda c, w, d: sb.paper_case(set={"beam.elements": [object()]}), T, "beam.elements"),
    # from_toml(text, name, set)
    ("from_toml-None", lambda c, w, d: sb.from_toml(None), T, "text"),
    ("from_toml-bytes", lambda c, w, d: sb.from_toml(PAPER.read_bytes()), T, "text"),
    ("from_toml-path", lambda c, w, d: sb.from_toml(PAPER), T, "text"),
    ("from_toml-empty", lambda c, w, d: sb.from_toml(""), E, ""),
    ("from_toml-garbage", lambda c, w, d: sb.from_toml("[[[", name="mine"), E, "mine"),
    ("from_toml-name-int", lambda c, w, d: sb.from_toml(PAPER.read_text(), name=5), T, "name"),
    ("from_toml-name-empty", lambda c, w, d: sb.from_toml(PAPER.read_text(), name=""), E, "name"),
    ("from_toml-set-list", lambda c, w, d: sb.from_toml(PAPER.read_text(), set=["x=1"]), T, "set"),
    # from_dict(tables, name, set)
    ("from_dict-None", lambda c, w, d: sb.from_dict(None), T, "tables"),
    ("from_dict-list", lambda c, w, d: sb.from_dict([1, 2]), T, "tables"),
    ("from_dict-str", lambda c, w, d: sb.from_dict("beam"), T, "tables"),
    ("from_dict-empty", lambda c, w, d: sb.from_dict({}), E, ""),
    ("from_dict-int-key", lambda c, w, d: sb.from_dict({1: {}}), T, "tables"),
    ("from_dict-nested-int-key", lambda c, w, d: sb.from_dict(with_beam(**{"x": {2: 3}})), T, "tables['beam']"),
    ("from_dict-nan", lambda c, w, d: sb.from_dict(with_beam(aspect_ratio=NAN)), E, "tables['beam']['aspect_ratio']"),
    ("from_dict-inf", lambda c, w, d: sb.from_dict(with_beam(aspect_ratio=-INF)), E, "finite"),
    ("from_dict-object", lambda c, w, d: sb.from_dict(with_beam(aspect_ratio=object())), T, "aspect_ratio"),
    ("from_dict-set-value", lambda c, w, d: sb.from_dict(with_beam(aspect_ratio={1, 2})), T, "aspect_ratio"),
    ("from_dict-huge-int", lambda c, w, d: sb.from_dict(with_beam(elements=2**70)), E, "elements"),
    ("from_dict-bad-theory", lambda c, w, d: sb.from_dict(with_beam(theory="newtonian")), E, "theory"),
    ("from_dict-name-None", lambda c, w, d: sb.from_dict(small_tables(), name=None), T, "name"),
    ("from_dict-set-str", lambda c, w, d: sb.from_dict(small_tables(), set="beam.elements=4"), T, "set"),
    # text the core cannot read (a lone surrogate, a NUL)
    ("from_toml-surrogate", lambda c, w, d: sb.from_toml("\udcff"), E, "text"),
    ("from_toml-name-NUL", lambda c, w, d: sb.from_toml(PAPER.read_text(), name="a\0b"), E, "name"),
    ("load-surrogate", lambda c, w, d: sb.load(str(d) + "/\udcff.toml"), E, "path"),
    ("load-NUL", lambda c, w, d: sb.load("cases/\0paper.toml"), E, "path"),
    ("set-surrogate-key", lambda c, w, d: sb.paper_case(set={"beam.\udcff": 1}), E, "set"),
    ("set-surrogate-value", lambda c, w, d: sb.paper_case(set={"beam.theory": "\udcff"}), E, "beam.theory"),
    ("from_dict-surrogate", lambda c, w, d: sb.from_dict(with_beam(theory="\udcff")), E, "theory"),
    ("statics-voltage-surrogate", lambda c, w, d: w.statics(voltage={"\udcff": 1}), E, "voltage"),
    ("sweep-over-surrogate", lambda c, w, d: sb.sweep(c, over={"beam.theory": ["\udcff"]}), E, "theory"),
    # Case(...) is not how a case is made
    ("Case-str", lambda c, w, d: sb.Case("cases/paper.toml"), T, "load"),
    ("Case-None", lambda c, w, d: sb.Case(None), T, "Case"),
    # Case.with_set(set)
    ("with_set-None", lambda c, w, d: c.with_set(None), T, "set"),
    ("with_set-list", lambda c, w, d: c.with_set(["beam.elements=4"]), T, "set"),
    ("with_set-str", lambda c, w, d: c.with_set("beam.elements=4"), T, "set"),
    ("with_set-unknown", lambda c, w, d: c.with_set({"control.no_such": 1}), E, "no_such"),
    ("with_set-nan", lambda c, w, d: c.with_set({"control.voltage_limit": NAN}), E, "voltage_limit"),
    ("with_set-zero-elements", lambda c, w, d: c.with_set({"beam.elements": 0}), E, "beam.elements"),
    # Case.with_limits(memory, time, output)
    ("limits-memory-float", lambda c, w, d: c.with_limits(memory=1.5e9), T, "memory"),
    ("limits-memory-bool", lambda c, w, d: c.with_limits(memory=True), T, "memory"),
    ("limits-memory-list", lambda c, w, d: c.with_limits(memory=[1]), T, "memory"),
    ("limits-memory-zero", lambda c, w, d: c.with_limits(memory=0), E, "memory"),
    ("limits-memory-negative", lambda c, w, d: c.with_limits(memory=-1), E, "memory"),
    ("limits-memory-word", lambda c, w, d: c.with_limits(memory="lots"), E, "memory"),
    ("limits-memory-empty", lambda c, w, d: c.with_limits(memory=""), E, "memory"),
    ("limits-memory-negative-text", lambda c, w, d: c.with_limits(memory="-5G"), E, "memory"),
    ("limits-time-str", lambda c, w, d: c.with_limits(time="10"), T, "time"),
    ("limits-time-bool", lambda c, w, d: c.with_limits(time=True), T, "time"),
    ("limits-time-zero", lambda c, w, d: c.with_limits(time=0), E, "time"),
    ("limits-time-minus-zero", lambda c, w, d: c.with_limits(time=-0.0), E, "time"),
    ("limits-time-negative", lambda c, w, d: c.with_limits(time=-1), E, "time"),
    ("limits-time-nan", lambda c, w, d: c.with_limits(time=NAN), E, "time"),
    ("limits-time-inf", lambda c, w, d: c.with_limits(time=INF), E, "time"),
    ("limits-time-huge-int", lambda c, w, d: c.with_limits(time=10**400), E, "time"),
    ("limits-output-dict", lambda c, w, d: c.with_limits(output={"a": 1}), T, "output"),
    ("limits-output-zero-text", lambda c, w, d: c.with_limits(output="0M"), E, "output"),
    # Case.modal(modes, shapes)
    ("modal-str", lambda c, w, d: c.modal("3"), T, "modes"),
    ("modal-float", lambda c, w, d: c.modal(2.0), T, "modes"),
    ("modal-float-fraction", lambda c, w, d: c.modal(2.5), T, "modes"),
    ("modal-bool", lambda c, w, d: c.modal(True), T, "modes"),
    ("modal-None", lambda c, w, d: c.modal(None), T, "modes"),
    ("modal-array", lambda c, w, d: c.modal(np.array([3])), T, "modes"),
    ("modal-zero", lambda c, w, d: c.modal(0), E, "modes"),
    ("modal-negative", lambda c, w, d: c.modal(-1), E, "modes"),
    ("modal-huge", lambda c, w, d: c.modal(2**70), E, "modes"),
    ("modal-shapes-str", lambda c, w, d: c.modal(2, shapes="no"), T, "shapes"),
    ("modal-shapes-int", lambda c, w, d: c.modal(2, shapes=0), T, "shapes"),
    ("modal-shapes-None", lambda c, w, d: c.modal(2, shapes=None), T, "shapes"),
    # Case.statics(tip_load, voltage, force, x, position)
    ("statics-tip-str", lambda c, w, d: c.statics(tip_load="1"), T, "tip_load"),
    ("statics-tip-bool", lambda c, w, d: c.statics(tip_load=True), T, "tip_load"),
    ("statics-tip-list", lambda c, w, d: c.statics(tip_load=[1.0]), T, "tip_load"),
    ("statics-tip-complex", lambda c, w, d: c.statics(tip_load=1j), T, "tip_load"),
    ("statics-tip-array", lambda c, w, d: c.statics(tip_load=np.array([1.0, 2.0])), T, "tip_load"),
    ("statics-tip-nan", lambda c, w, d: c.statics(tip_load=NAN), E, "tip_load"),
    ("statics-tip-inf", lambda c, w, d: c.statics(tip_load=INF), E, "tip_load"),
    ("statics-tip-huge-int", lambda c, w, d: c.statics(tip_load=10**400), E, "tip_load"),
    ("statics-voltage-str", lambda c, w, d: c.statics(voltage="100"), T, "voltage"),
    ("statics-voltage-bool", lambda c, w, d: c.statics(voltage=True), T, "voltage"),
    ("statics-voltage-nan", lambda c, w, d: c.statics(voltage=NAN), E, "voltage"),
    ("statics-voltage-list-nan", lambda c, w, d: c.statics(voltage=[NAN]), E, "voltage[0]"),
    ("statics-voltage-list-str", lambda c, w, d: c.statics(voltage=["1"]), T, "voltage[0]"),
    ("statics-voltage-list-None", lambda c, w, d: c.statics(voltage=[None]), T, "voltage[0]"),
    ("statics-voltage-empty-list", lambda c, w, d: c.statics(voltage=[]), E, "voltage"),
    ("statics-voltage-2d", lambda c, w, d: c.statics(voltage=np.ones((2, 2))), E, "voltage"),
    ("statics-voltage-set", lambda c, w, d: c.statics(voltage={1.0, 2.0}), T, "voltage"),
    ("statics-voltage-too-many", lambda c, w, d: w.statics(voltage=[1.0, 2.0, 3.0]), E, "2 channels"),
    ("statics-voltage-key-float", lambda c, w, d: w.statics(voltage={1.5: 3}), T, "voltage"),
    ("statics-voltage-key-None", lambda c, w, d: w.statics(voltage={None: 3}), T, "voltage"),
    ("statics-voltage-key-bool", lambda c, w, d: w.statics(voltage={True: 3}), T, "voltage"),
    ("statics-voltage-key-zero", lambda c, w, d: w.statics(voltage={0: 3}), E, "channel"),
    ("statics-voltage-key-huge", lambda c, w, d: w.statics(voltage={2**70: 3}), E, "voltage"),
    ("statics-voltage-key-unknown", lambda c, w, d: w.statics(voltage={"middle": 3}), E, "middle"),
    ("statics-voltage-key-empty", lambda c, w, d: w.statics(voltage={"": 3}), E, "voltage"),
    ("statics-voltage-value-str", lambda c, w, d: w.statics(voltage={1: "100"}), T, "voltage[1]"),
    ("statics-voltage-empty-dict", lambda c, w, d: w.statics(voltage={}), E, "voltage"),
    ("statics-force-no-place", lambda c, w, d: c.statics(force=1.0), E, "position"),
    ("statics-place-no-force", lambda c, w, d: c.statics(x=0.01), E, "force"),
    ("statics-x-negative", lambda c, w, d: c.statics(force=1.0, x=-0.01), E, "x"),
    ("statics-x-beyond-the-tip", lambda c, w, d: c.statics(force=1.0, x=1.0e3), E, "x"),
    ("statics-x-str", lambda c, w, d: c.statics(force=1.0, x="0.01"), T, "x"),
    ("statics-position-beyond", lambda c, w, d: c.statics(force=1.0, position=1.5), E, "position"),
    ("statics-position-negative", lambda c, w, d: c.statics(force=1.0, position=-0.1), E, "position"),
    ("statics-position-at-the-support", lambda c, w, d: c.statics(force=1.0, position=0), E, "support"),
    ("statics-position-str", lambda c, w, d: c.statics(force=1.0, position="0.5"), T, "position"),
    ("statics-x-and-position", lambda c, w, d: c.statics(force=1.0, x=0.01, position=0.5), E, "position"),
    ("statics-force-nan", lambda c, w, d: c.statics(force=NAN, position=0.5), E, "force"),
    ("statics-two-loads", lambda c, w, d: c.statics(tip_load=1.0, voltage=1.0), E, "exactly one"),
    ("statics-no-load", lambda c, w, d: c.statics(), E, "exactly one"),
    # Case.simulate(history)
    ("simulate-history-str", lambda c, w, d: c.simulate(history="yes"), T, "history"),
    ("simulate-history-None", lambda c, w, d: c.simulate(history=None), T, "history"),
    ("simulate-history-int", lambda c, w, d: c.simulate(history=1), T, "history"),
    # Case.state_space(loop, inputs, outputs, coordinates)
    ("ss-loop-int", lambda c, w, d: c.state_space(loop=1), T, "loop"),
    ("ss-loop-None", lambda c, w, d: c.state_space(loop=None), T, "loop"),
    ("ss-loop-word", lambda c, w, d: c.state_space(loop="half-open"), E, "loop"),
    ("ss-loop-capital", lambda c, w, d: c.state_space(loop="Open"), E, "loop"),
    ("ss-coordinates-word", lambda c, w, d: c.state_space(coordinates="nodal"), E, "coordinates"),
    ("ss-coordinates-list", lambda c, w, d: c.state_space(coordinates=["modal"]), T, "coordinates"),
    ("ss-inputs-int", lambda c, w, d: c.state_space(inputs=1), T, "inputs"),
    ("ss-inputs-list-int", lambda c, w, d: c.state_space(inputs=[0]), T, "inputs[0]"),
    ("ss-inputs-dict", lambda c, w, d: c.state_space(inputs={"voltage": 1}), T, "inputs"),
    ("ss-inputs-empty", lambda c, w, d: c.state_space(inputs=[]), E, "inputs"),
    ("ss-outputs-unknown", lambda c, w, d: c.state_space(outputs=["tip_velocity"]), E, "outputs"),
    ("ss-outputs-array", lambda c, w, d: c.state_space(outputs=np.array(["voltage"])), T, "outputs"),
    ("to_control-name-int", lambda c, w, d: c.state_space(loop="open").to_control(name=5), T, "name"),
    # sweep(case, over, compare, threads)
    ("sweep-case-str", lambda c, w, d: sb.sweep("paper", over={"beam.aspect_ratio": [8]}), T, "case"),
    ("sweep-case-None", lambda c, w, d: sb.sweep(None, over={"beam.aspect_ratio": [8]}), T, "case"),
    ("sweep-case-path", lambda c, w, d: sb.sweep(PAPER, over={"beam.aspect_ratio": [8]}), T, "case"),
    ("sweep-over-None", lambda c, w, d: sb.sweep(c, over=None), T, "over"),
    ("sweep-over-list", lambda c, w, d: sb.sweep(c, over=[("beam.aspect_ratio", [8])]), T, "over"),
    ("sweep-over-empty", lambda c, w, d: sb.sweep(c, over={}), E, "over"),
    ("sweep-over-int-key", lambda c, w, d: sb.sweep(c, over={1: [2]}), T, "over"),
    ("sweep-over-no-values", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": []}), E, "aspect_ratio"),
    ("sweep-over-nan", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8, NAN]}), E, "finite"),
    ("sweep-over-None-value", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [None]}), T, "aspect_ratio"),
    ("sweep-over-nested", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [[8, 9]]}), T, "aspect_ratio"),
    ("sweep-over-2d", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": np.ones((2, 2))}), E, "aspect_ratio"),
    ("sweep-over-dict-value", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": {"a": 1}}), T, "aspect_ratio"),
    ("sweep-over-None-axis", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": None}), T, "aspect_ratio"),
    ("sweep-over-empty-text", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": ""}), E, "aspect_ratio"),
    ("sweep-over-comma-word", lambda c, w, d: sb.sweep(c, over={"beam.theory": ["a,b"]}), E, "theory"),
    ("sweep-over-unknown-key", lambda c, w, d: sb.sweep(c, over={"beam.no_such": [1]}), E, "no_such"),
    ("sweep-over-bad-text", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": "8:"}), E, "aspect_ratio"),
    ("sweep-compare-word", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, compare="material"), E, "compare"),
    ("sweep-compare-bool", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, compare=True), T, "compare"),
    ("sweep-threads-0", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads=0), E, "threads"),
    ("sweep-threads--1", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads=-1), E, "threads"),
    ("sweep-threads-True", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads=True), T, "threads"),
    ("sweep-threads-float", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads=2.0), T, "threads"),
    ("sweep-threads-str", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads="2"), T, "threads"),
    ("sweep-threads-huge", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads=2**70), E, "threads"),
    ("sweep-threads-million", lambda c, w, d: sb.sweep(c, over={"beam.aspect_ratio": [8]}, threads=10**6), E, "threads"),
]


@pytest.mark.parametrize(
    "call, expected, words", [h[1:] for h in HOSTILE], ids=[h[0] for h in HOSTILE]
)
def test_hostile_arguments_are_refused_with_a_typed_error(call, expected, words, case, two, tmp_path):
    with pytest.raises(BaseException) as info:
        call(case, two, tmp_path)
    error = info.value
    assert type(error) is expected, f"{type(error).__module__}.{type(error).__name__}: {error}"
    assert words in str(error), str(error)
    if expected is E:
        assert isinstance(error, ValueError) and error.rule


def test_the_inventory_is_the_api():
    import inspect

    found = {}
    for name in sb.__all__:
        obj = getattr(sb, name)
        if inspect.isfunction(obj):
            found[name] = obj
        elif inspect.isclass(obj) and not issubclass(obj, BaseException):
            for attr, member in vars(obj).items():
                if inspect.isfunction(member) and not attr.startswith("_"):
                    found[f"{name}.{attr}"] = member
    found["Case"] = sb.Case.__init__
    for name, fn in found.items():
        params = [p for p in inspect.signature(fn).parameters if p != "self"]
        assert name in INVENTORY, f"{name} is public but not in the inventory"
        assert params == list(INVENTORY[name]), f"{name}{params}: update the inventory"
    assert set(INVENTORY) == set(found)
    assert sum(len(args) for args in INVENTORY.values()) == 31 and len(INVENTORY) == 17


def test_there_are_many_hostile_calls():
    assert len(HOSTILE) >= 60
    assert len({h[0] for h in HOSTILE}) == len(HOSTILE)


def test_argument_errors_carry_the_argument_as_key(case):
    with pytest.raises(sb.InputError) as error:
        sb.sweep(case, over={"beam.aspect_ratio": [8]}, threads=0)
    assert error.value.key == "threads" and "at least 1" in error.value.rule
    with pytest.raises(sb.InputError) as error:
        case.statics(tip_load=NAN)
    assert error.value.key == "tip_load" and error.value.rule == "must be finite"
    with pytest.raises(sb.InputError) as error:
        sb.paper_case(set={"beam.aspect_ratio": INF})
    assert error.value.key == "set['beam.aspect_ratio']"


# ------------------------------------------------------------------ the valid edges


def test_numpy_scalars_ints_and_paths_are_accepted(case):
    a = sb.paper_case(set={"beam.aspect_ratio": np.float64(9.5), "beam.elements": np.int64(4)})
    assert a.summary()["aspect_ratio"] == 9.5 and a.summary()["elements"] == 4
    assert sb.load(PAPER).summary() == sb.load(str(PAPER)).summary()
    assert len(case.modal(np.int64(2), shapes=np.bool_(False)).frequencies_hz) == 2
    ref = case.statics(tip_load=1.0).tip_deflection
    for load in (1, np.float64(1.0), np.float32(1.0), np.int32(1)):
        assert case.statics(tip_load=load).tip_deflection == pytest.approx(ref, rel=1e-6)
    assert case.statics(tip_load=-0.0).tip_deflection == 0.0
    volts = case.statics(voltage=100).tip_deflection
    assert case.statics(voltage=np.float32(100)).tip_deflection == pytest.approx(volts, rel=1e-6)
    assert case.statics(voltage=np.array(100.0)).tip_deflection == volts
    assert case.statics(voltage=np.array([100.0])).tip_deflection == pytest.approx(volts, rel=1e-12)
    at_tip = case.statics(force=1.0, position=1).tip_deflection
    assert at_tip == pytest.approx(ref, rel=1e-9)
    half = case.statics(force=1.0, position=0.5).tip_deflection
    assert case.statics(force=np.float64(1.0), position=np.float64(0.5)).tip_deflection == half
    length = case.summary()["length"]
    assert case.statics(force=1, x=np.float32(length / 2)).tip_deflection == pytest.approx(half, rel=1e-6)


def test_limits_accept_ints_texts_and_numpy(case):
    assert len(case.with_limits(memory=np.int64(2**33), time=np.float64(10), output="64M").modal(1).frequencies_hz) == 1
    # more bytes than any machine has is no limit at all, not an overflow
    assert len(case.with_limits(memory=2**70, time=10**6, output=2**64).modal(1).frequencies_hz) == 1


def test_names_sweeps_and_tables_accept_their_documented_forms(case):
    model = case.state_space(loop="open", inputs="voltage", outputs=("tip_deflection",))
    assert model.inputs == ["voltage"] and model.outputs == ["tip_deflection"]
    columns = sb.sweep(case, over={"beam.aspect_ratio": np.float64(9.0)}, threads=np.int64(1))
    assert list(columns["beam.aspect_ratio"]) == [9.0]
    columns = sb.sweep(case, over={"beam.elements": range(4, 6)}, threads=1)
    assert list(columns["beam.elements"]) == [4.0, 5.0]
    tables = small_tables()
    tables["beam"]["aspect_ratio"] = np.float64(10.0)
    tables["laminate"]["width_ratio"] = np.int64(2)
    assert sb.from_dict(tables, name="mine").summary()["aspect_ratio"] == 10.0
    assert sb.from_toml(PAPER.read_text(), set={"beam.elements": 4}).summary()["elements"] == 4
    assert case.with_set({}).summary() == case.summary()


def test_a_panic_of_the_core_is_never_let_through(monkeypatch):
    """The last line of defence: were the core to panic, the caller sees a
    NumericalError, not pyo3's PanicException (a BaseException)."""
    from smartbeam import _call

    class PanicException(BaseException):
        pass

    def boom():
        raise PanicException("index out of bounds")

    with pytest.raises(sb.NumericalError, match="internal error"):
        _call(boom)
    # A real panic of the core: both kinds of channel voltages at once, which the Python
    # layer never passes (the core says `unreachable`).
    native = sb.paper_case(set={"beam.elements": 4})._native
    with pytest.raises(sb.NumericalError, match="internal error") as error:
        _call(native.statics, None, None, [1.0], [("1", 1.0)], None, None)
    assert error.value.details["kind"] == "internal"


def test_the_exceptions_are_the_package_s():
    assert sb.InputError.__module__ == sb.NumericalError.__module__ == "smartbeam"
    assert issubclass(sb.InputError, ValueError) and issubclass(sb.InputError, sb.SmartbeamError)
    assert issubclass(sb.NumericalError, RuntimeError)
