"""smartbeam: laminated piezoelectric ("smart") beams, Timoshenko vs Euler-Bernoulli.

Models, statics, modes, active vibration control and state-space export, computed by the
smartbeam Rust library (the same numbers as the ``smartbeam`` command line).

>>> import smartbeam as sb
>>> case = sb.paper_case()                      # or sb.load("cases/paper.toml", set={...})
>>> run = case.simulate()
>>> run.settling_time, run.peak_voltage         # doctest: +SKIP
>>> sys = case.state_space(loop="open").to_control()   # a python-control StateSpace

Every result carries the inputs that produced it (``.case``, a dict: stack, voltage limit,
tip mass, initial ratio, mesh, fingerprint) and its ``.status``.

Every argument is checked before the work starts: one of the wrong type raises
``TypeError``, one out of range :class:`InputError` (``key`` the argument's name, ``rule``
the rule), both with a message that starts with the argument's name
(``threads: must be at least 1 (got 0)``). Numbers may be ``int``, ``float`` or NumPy
scalars; ``bool`` is not a number, and a float is not an integer.
"""

from __future__ import annotations

import json
import numbers
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from . import _check, _native
from ._errors import InputError, NumericalError, SmartbeamError

__version__ = _native.__version__

__all__ = [
    "Case",
    "load",
    "paper_case",
    "from_dict",
    "from_toml",
    "sweep",
    "SmartbeamError",
    "InputError",
    "NumericalError",
    "Result",
    "Section",
    "Modes",
    "Statics",
    "Simulation",
    "History",
    "Stability",
    "StateSpace",
]


# --------------------------------------------------------------------------- errors


def _raise(error: Exception) -> None:
    args = error.args
    details: Dict[str, Any] = {}
    if len(args) == 2 and isinstance(args[1], str):
        try:
            details = json.loads(args[1])
        except ValueError:
            details = {}
    message = args[0] if args else str(error)
    if isinstance(error, ValueError):
        raise InputError(message, details) from None
    raise NumericalError(message, details) from None


def _call(fn, *args, **kwargs):
    try:
        return fn(*args, **kwargs)
    except (ValueError, RuntimeError) as error:
        if type(error) in (ValueError, RuntimeError):
            _raise(error)
        raise
    except BaseException as error:
        # A panic of the compiled core (pyo3's PanicException, a BaseException) is a bug of
        # smartbeam, never the caller's: it is said as such, not let through.
        if type(error).__name__ == "PanicException":
            raise NumericalError(
                f"internal error in smartbeam (please report it): {error}",
                {"kind": "internal", "rule": "the library panicked"},
            ) from None
        raise


# --------------------------------------------------------------------------- results


def _read_only(*arrays) -> None:
    for array in arrays:
        if array is not None:
            array.setflags(write=False)


def _arrays(raw: Mapping[str, Any]) -> Dict[str, np.ndarray]:
    out = {}
    for name, (data, shape) in raw.items():
        out[name] = np.frombuffer(data, dtype="<f8").reshape(shape)
    return out


class Result:
    """A result: attribute access to the library's fields, plus ``case`` and ``status``.

    ``as_dict()`` is the object the command line's ``--json`` prints for the same case,
    without the long series (a simulation's history, a model's matrices), which are
    read-only NumPy arrays on the result instead. The JSON from the library is decoded on
    first use.
    """

    def __init__(self, data: Union[str, Dict[str, Any]]):
        self._raw = data

    @property
    def _data(self) -> Dict[str, Any]:
        if isinstance(self._raw, str):
            self._raw = self._decode(json.loads(self._raw))
        return self._raw

    def _decode(self, data: Dict[str, Any]) -> Dict[str, Any]:
        return data

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self._data[name]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no field {name!r}; fields: {sorted(self._data)}"
            ) from None

    def __dir__(self) -> Iterable[str]:
        return list(super().__dir__()) + list(self._data)

    @property
    def case(self) -> Dict[str, Any]:
        """The inputs that produced this result (stack, mesh, controller, fingerprint)."""
        return self._data["case"]

    @property
    def status(self) -> str:
        """One word on the outcome (``ok``, ``settled``, ``asymptotically_stable``, ...)."""
        return self._data["status"]

    def as_dict(self) -> Dict[str, Any]:
        """The result as plain data (the CLI's ``--json``)."""
        return self._data

    def __repr__(self) -> str:
        case = self._data.get("case", {})
        return (
            f"<{type(self).__name__} {self._data.get('status')}: {case.get('theory')} beam, "
            f"L/h = {case.get('aspect_ratio')}, {case.get('elements')} elements>"
        )


class Section(Result):
    """Section properties (paper eqs. 8-9, 14, 20): ``section`` holds I1, I3, EI, kGA, J1
    under their physical names (``mass_per_length``, ``bending_stiffness``, ...)."""


class Modes(Result):
    """Natural frequencies (``frequencies_hz``, ``angular_frequencies``) and, when asked
    for, the mass-normalised shapes at the nodes (``x``, ``deflection``, ``rotation``)."""

    def __init__(self, data: Dict[str, Any]):
        super().__init__(data)
        self.frequencies_hz = np.asarray(data["frequencies_hz"], dtype=float)
        self.angular_frequencies = np.asarray(data["angular_frequencies"], dtype=float)
        shapes = data.get("mode_shapes") or []
        if shapes:
            self.x = np.asarray(shapes[0]["x"], dtype=float)
            self.deflection = np.array([s["deflection"] for s in shapes], dtype=float)
            self.rotation = np.array([s["rotation"] for s in shapes], dtype=float)
        else:
            self.x = self.deflection = self.rotation = None
        _read_only(self.frequencies_hz, self.angular_frequencies, self.x, self.deflection, self.rotation)


class Statics(Result):
    """Static response: ``tip_deflection`` (m), ``tip_rotation`` (rad), ``tip_slope``,
    ``sensor_charges`` (C), ``sensor_voltages`` (V), the nodal ``shape``."""


class History:
    """Sampled time histories (NumPy arrays of one length): ``t`` (s), ``tip_deflection``
    (m), ``tip_rotation`` (rad), ``voltage`` (V, the first channel's), ``energy`` (J),
    ``energy_rate`` (W), ``sensor_voltages`` / ``sensor_currents`` (one row per sensor),
    ``channel_voltages`` (one row per channel: every channel's applied voltage; one row,
    ``voltage``, for a beam of one channel) and ``sensor_channels`` (the channel, numbered
    from 1 at x = 0, of each sensor row: with several channels the rows are every channel's
    sensors in channel order)."""

    def __init__(self, arrays: Dict[str, np.ndarray]):
        self.t = arrays["t"]
        self.tip_deflection = arrays["tip_deflection"]
        self.tip_rotation = arrays["tip_rotation"]
        self.voltage = arrays["voltage"]
        self.energy = arrays["energy"]
        self.energy_rate = arrays["energy_rate"]
        self.sensor_voltages = arrays["sensor_voltages"]
        self.sensor_currents = arrays["sensor_currents"]
        if "channel_voltages" in arrays:
            self.channel_voltages = arrays["channel_voltages"]
            self.sensor_channels = arrays["sensor_channels"].astype(int)
        else:
            self.channel_voltages = self.voltage.reshape(1, -1)
            self.sensor_channels = np.ones(len(self.sensor_voltages), dtype=int)
        _read_only(self.sensor_channels)

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        end = self.t[-1] if len(self.t) else 0.0
        return f"<History {len(self.t)} samples on [0, {end:.6g}] s>"


class Simulation(Result):
    """The closed-loop response from the paper's initial condition: ``gain``,
    ``peak_voltage`` (V), ``settling_time`` (s, None when it does not settle), ``settling``,
    ``stable``, ``stability`` (dict), and ``history`` (a :class:`History`, or None)."""

    def __init__(self, data: Union[str, Dict[str, Any]], arrays: Dict[str, np.ndarray]):
        super().__init__(data)
        self.history: Optional[History] = History(arrays) if arrays else None

    def _decode(self, data: Dict[str, Any]) -> Dict[str, Any]:
        data.pop("history", None)  # the arrays are in .history
        return data

    @property
    def stable(self) -> bool:
        """Whether the linear loop is asymptotically stable (certified)."""
        return bool(self._data["stability"]["stable"])


class Stability(Result):
    """Closed-loop eigenvalues at the case's gain: ``eigenvalues`` (complex array, 1/s),
    ``max_real_part``, ``stable``, ``verdict``, ``error_bounds``, ``gain``."""

    def __init__(self, data: Dict[str, Any]):
        super().__init__(data)
        pairs = np.asarray(data["eigenvalues"], dtype=float).reshape(-1, 2)
        self.eigenvalues = pairs[:, 0] + 1j * pairs[:, 1]
        self.error_bounds = np.asarray(data["error_bounds"], dtype=float)
        _read_only(self.eigenvalues, self.error_bounds)


class StateSpace(Result):
    """The linear model ``x' = A x + B u``, ``y = C x + D u`` with named signals.

    ``A, B, C, D`` and ``x0`` (the paper's initial state in the same coordinates) are NumPy
    arrays; ``states``, ``inputs`` (``voltage``, ``tip_load``) and ``outputs``
    (``tip_deflection``, ``tip_rotation``, ``sensorK_charge``, ``sensorK_voltage``,
    ``feedback_rate``, ``voltage``) are lists of names. The closed loop is
    ``V = -G * feedback_rate + voltage`` (the input).

    A beam of several channels (patches) is a MIMO model: the inputs are
    ``voltage_1 ... voltage_m`` (numbered from x = 0; ``channels`` holds the patch
    names) and ``tip_load``, and every per-channel output carries the channel's number
    (``sensorK_charge_j``, ``sensorK_voltage_j``, ``feedback_rate_j``, ``voltage_j``).
    Its closed loop is decentralised, ``V_j = -G_j * feedback_rate_j + voltage_j`` with
    ``channel_gains`` the ``G_j`` (empty for the open loop and for one channel).
    """

    def __init__(self, data: Dict[str, Any], arrays: Dict[str, np.ndarray]):
        data = {k: v for k, v in data.items() if k not in ("A", "B", "C", "D", "x0")}
        super().__init__(data)
        self.A = arrays["A"]
        self.B = arrays["B"]
        self.C = arrays["C"]
        self.D = arrays["D"]
        self.x0 = arrays["x0"]
        self.states = list(data["states"])
        self.inputs = list(data["inputs"])
        self.outputs = list(data["outputs"])
        self.channels = list(data.get("channels", []))
        self.channel_gains = [float(g) for g in data.get("channel_gains", [])]

    def to_control(self, name: Optional[str] = None):
        """The model as a python-control ``StateSpace`` with these signal names, called
        ``name`` (a str; None: ``smartbeam_open_loop`` or ``smartbeam_closed_loop``)."""
        name = _check.check_str("name", name, optional=True, nonempty=True)
        try:
            import control  # type: ignore
        except ImportError:
            raise ImportError(
                "StateSpace.to_control() needs python-control: pip install control "
                "(or pip install 'smartbeam[control]')"
            ) from None
        kind = self._data.get("kind", "open")
        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=self.states,
            inputs=self.inputs,
            outputs=self.outputs,
            name=name or f"smartbeam_{kind}_loop",
        )


# --------------------------------------------------------------------------- cases


class Case:
    """A validated case: one beam, its controller and its settings.

    Make one with :func:`load`, :func:`paper_case`, :func:`from_dict` or :func:`from_toml`
    (not by calling ``Case(...)``).
    """

    def __init__(self, native: "_native.NativeCase"):
        if not isinstance(native, _native.NativeCase):
            raise TypeError(
                "Case: make a case with smartbeam.load(path), paper_case(), from_dict(tables) "
                f"or from_toml(text), not Case(...) (got {_check._show(native)})"
            )
        self._native = native

    def __repr__(self) -> str:
        s = self.summary()
        return (
            f"<smartbeam.Case {s['file']}: {s['theory']} beam, L/h = {s['aspect_ratio']:g}, "
            f"{s['elements']} elements>"
        )

    def summary(self) -> Dict[str, Any]:
        """What results of this case carry of it (stack, mesh, controller, ...)."""
        return json.loads(self._native.summary())

    def with_set(self, set: Mapping[str, Any]) -> "Case":
        """The same case with more overrides: ``set`` is a dict from case keys (str) to
        values (a number, a string, a bool, None for absent, or a list of them), as
        ``{"beam.elements": 20}``."""
        sets = _check.overrides("set", _check.check_mapping("set", set))
        return Case(_call(self._native.with_set, sets))

    def with_limits(
        self,
        memory: Optional[Union[str, int]] = None,
        time: Optional[float] = None,
        output: Optional[Union[str, int]] = None,
    ) -> "Case":
        """The same case with other resource limits: ``memory`` and ``output`` an int of
        bytes (>= 1) or a text such as ``"512M"``, ``"64G"``; ``time`` a number of seconds
        (> 0) (the command line's ``--memory-limit``, ``--time-limit``,
        ``--output-limit``; None keeps the limit; defaults: half the physical memory,
        3600 s, 100 MB). A run estimated beyond them is refused."""
        memory = _check.check_size("memory", memory)
        time = _check.check_number("time", time, optional=True, positive=True, unit="s")
        output = _check.check_size("output", output)
        return Case(_call(self._native.with_limits, memory, time, output))

    def section(self) -> Section:
        """Section properties I1, I3, EI, kGA, J1 and the sensor constants."""
        return Section(json.loads(_call(self._native.section)))

    def modal(self, modes: int = 6, shapes: bool = True) -> Modes:
        """The lowest ``modes`` natural frequencies (an int >= 1; a model with fewer gives
        all it has), with mode shapes unless ``shapes=False`` (a bool)."""
        modes = _check.check_int("modes", modes, minimum=1, maximum=_MAX_COUNT)
        shapes = _check.check_bool("shapes", shapes)
        return Modes(json.loads(_call(self._native.modal, modes, shapes)))

    def statics(
        self,
        tip_load: Optional[float] = None,
        voltage: Union[None, float, Sequence[float], Mapping[Union[int, str], float]] = None,
        force: Optional[float] = None,
        x: Optional[float] = None,
        position: Optional[float] = None,
    ) -> Statics:
        """The static response to one load (every number finite): a tip load ``P`` (N); an
        actuator voltage ``V`` (V), one number for every channel, a sequence with one per
        channel (in the channel order, numbered from x = 0), or a mapping from channel
        number (an int from 1) or patch name (a str) to volts, ``{"root": 100, 2: -50}``
        (others get 0 V), as the CLI's ``--voltage root=100,2=-50``; or a transverse
        ``force`` (N) at ``x`` (m, 0 <= x <= L) or at ``position`` (a fraction of L,
        0 <= position <= 1)."""
        tip_load = _check.check_number("tip_load", tip_load, optional=True, unit="N")
        force = _check.check_number("force", force, optional=True, unit="N")
        x = _check.check_number("x", x, optional=True, minimum=0.0, unit="m")
        position = _check.check_number(
            "position", position, optional=True, minimum=0.0, maximum=1.0
        )
        voltage, voltages, named = _voltages(voltage)
        if position is not None:
            if x is not None:
                raise _check.input_error("position", "give x (m) or position (of L), not both")
            x = position * self.summary()["length"]
        if (force is None) != (x is None):
            raise _check.input_error(
                "force" if force is None else "x",
                "a force needs its place, x (m) or position (of L), and a place its force",
            )
        return Statics(
            json.loads(
                _call(self._native.statics, tip_load, voltage, voltages, named, force, x)
            )
        )

    def simulate(self, history: bool = True) -> Simulation:
        """The closed-loop response from the paper's initial condition (gain calibrated as
        the case says), with its time histories unless ``history=False`` (a bool)."""
        history = _check.check_bool("history", history)
        data, arrays = _call(self._native.simulate, history)
        return Simulation(data, _arrays(arrays))

    def stability(self) -> Stability:
        """Closed-loop eigenvalues and the certified stability verdict."""
        return Stability(json.loads(_call(self._native.stability)))

    def state_space(
        self,
        loop: str = "closed",
        inputs: Optional[Union[str, Sequence[str]]] = None,
        outputs: Optional[Union[str, Sequence[str]]] = None,
        coordinates: str = "modal",
    ) -> StateSpace:
        """The linear state-space model of the ``loop`` ``"open"`` or ``"closed"``.

        ``inputs`` / ``outputs`` select signals by name: None (all), one name, or a
        non-empty list of names. ``coordinates`` is ``"modal"`` (the solvers'
        mass-normalised modal coordinates) or ``"physical"`` (nodal W, phi and their
        rates).
        """
        loop = _check.check_choice("loop", loop, ("open", "closed"))
        inputs = _check.check_names("inputs", inputs)
        outputs = _check.check_names("outputs", outputs)
        coordinates = _check.check_choice("coordinates", coordinates, ("modal", "physical"))
        data, arrays = _call(self._native.state_space, loop, coordinates)
        system = StateSpace(json.loads(data), _arrays(arrays))
        return _select(system, inputs, outputs)


# The largest count (modes, threads) passed on: beyond it the core's own rules (at most
# the model's degrees of freedom) would be reached by a number that cannot be meant.
_MAX_COUNT = 1 << 32
_MAX_THREADS = 1024  # the core's study::parallel::MAX_THREADS


def _voltages(voltage: Any):
    """``statics(voltage=...)`` as the core's (voltage, voltages, named)."""
    if voltage is None:
        return None, None, None
    if _check.is_number(voltage):
        return _check.check_number("voltage", voltage, unit="V"), None, None
    if isinstance(voltage, Mapping):
        named = []
        for key, value in voltage.items():
            where = f"voltage[{key!r}]"
            if isinstance(key, str):
                _check.check_str("voltage: a channel name", key, nonempty=True)
                channel = key
            elif _check.is_bool(key) or not isinstance(key, numbers.Integral):
                raise _check.type_error(
                    "voltage: a key",
                    "a channel number (an int from 1) or a patch name (a str)",
                    key,
                )
            else:
                channel = str(_check.check_int("voltage: a channel number", key, minimum=1))
            named.append((channel, _check.check_number(where, value, unit="V")))
        if not named:
            raise _check.input_error("voltage", "give at least one channel's voltage")
        return None, None, named
    if isinstance(voltage, np.ndarray):
        if voltage.ndim == 0:
            return _check.check_number("voltage", voltage.item(), unit="V"), None, None
        if voltage.ndim != 1:
            raise _check.input_error(
                "voltage", f"must be one-dimensional (got shape {voltage.shape})"
            )
        voltage = voltage.tolist()
    if not isinstance(voltage, Sequence) or isinstance(voltage, (str, bytes, bytearray)):
        raise _check.type_error(
            "voltage",
            "a number, a list of numbers (one per channel) or a dict from channel to volts",
            voltage,
        )
    if not voltage:
        raise _check.input_error("voltage", "give one voltage per channel (the list is empty)")
    values = [
        _check.check_number(f"voltage[{i}] (channel {i + 1})", v, unit="V")
        for i, v in enumerate(voltage)
    ]
    return None, values, None


def _select(system: StateSpace, inputs, outputs) -> StateSpace:
    def indices(wanted, names, what):
        if wanted is None:
            return list(range(len(names)))
        unknown = [w for w in wanted if w not in names]
        if unknown:
            raise InputError(
                f"{what}: unknown signal(s) {unknown}; the model has {names}",
                {"key": what, "rule": f"must be among {names}"},
            )
        return [names.index(w) for w in wanted]

    i = indices(inputs, system.inputs, "inputs")
    o = indices(outputs, system.outputs, "outputs")
    data = dict(system.as_dict())
    data["inputs"] = [system.inputs[k] for k in i]
    data["outputs"] = [system.outputs[k] for k in o]
    arrays = {
        "A": system.A,
        "B": system.B[:, i],
        "C": system.C[o, :],
        "D": system.D[np.ix_(o, i)],
        "x0": system.x0,
    }
    return StateSpace(data, arrays)


def load(path: Union[str, "os.PathLike[str]"], set: Optional[Mapping[str, Any]] = None) -> Case:
    """Reads and validates a case file: ``path`` a str or ``pathlib.Path`` of an existing
    file, ``set`` None or a dict of overrides from case keys (str) to values (a number, a
    string, a bool, None for absent, or a list of them):
    ``set={"beam.aspect_ratio": 12, "tip_mass": None}``."""
    path = _check.check_path("path", path)
    return Case(_call(_native.load, path, _check.overrides("set", set)))


def paper_case(set: Optional[Mapping[str, Any]] = None) -> Case:
    """The paper's beam (PVF2/PZT/Al/PZT/PVF2, L/h = 10, tip sphere, 500 V), built in,
    with ``set`` (None or a dict of overrides, as for :func:`load`)."""
    return Case(_call(_native.paper_case, _check.overrides("set", set)))


def from_toml(text: str, name: str = "<string>", set: Optional[Mapping[str, Any]] = None) -> Case:
    """A case from ``text`` (a str, the text of a case file), called ``name`` (a str) in
    messages, with ``set`` (None or a dict of overrides, as for :func:`load`)."""
    text = _check.check_str("text", text)
    name = _check.check_str("name", name, nonempty=True)
    return Case(_call(_native.from_toml, text, name, _check.overrides("set", set)))


def from_dict(
    tables: Mapping[str, Any], name: str = "<dict>", set: Optional[Mapping[str, Any]] = None
) -> Case:
    """A case from ``tables``, a dict with the case file's tables and keys (string keys;
    values dicts, lists, strings, bools, finite numbers, NumPy scalars or arrays; None for
    absent), e.g.
    ``{"laminate": {"width_ratio": 2, "layers": [...]}, "beam": {"aspect_ratio": 10}}``;
    ``name`` (a str) names it in messages; ``set`` as for :func:`load`."""
    tables = _check.check_mapping("tables", tables)
    plain = _check.plain_tables("tables", tables)
    name = _check.check_str("name", name, nonempty=True)
    sets = _check.overrides("set", set)
    try:
        return Case(_call(_native.from_json, json.dumps(plain, allow_nan=False), name, sets))
    except InputError as error:
        # the line and column are those of the dict's TOML rendering, not of a file
        error.details.pop("line", None)
        error.details.pop("column", None)
        raise


# --------------------------------------------------------------------------- sweeps


def sweep(
    case: Case,
    over: Mapping[str, Any],
    compare: Optional[str] = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """Runs ``case`` (a :class:`Case`) over a grid (first axis slowest), in parallel in
    Rust with the GIL released; Ctrl-C stops it between points (``KeyboardInterrupt``).

    ``over`` is a non-empty dict from case keys (str) to values: a list or 1-D array of
    numbers, bools or words, one number, or a text as the CLI's ``--over``
    (``{"beam.aspect_ratio": np.arange(5, 50.5, 0.5)}``; ``"tip_mass": ["off", "on"]``);
    ``compare`` is None or ``"theory"`` (each point with both theories); ``threads`` None
    (all cores) or an int from 1 to 1024.
    Returns the columns of ``sweep.csv`` as a dict of arrays (float arrays with NaN where a
    value does not exist; bool arrays for flags; object arrays for words), so
    ``pandas.DataFrame(result)`` works.

    Ctrl-C is seen when the sweep runs on the main thread (where Python handles signals);
    the points already computed are then discarded.
    """
    if not isinstance(case, Case):
        raise _check.type_error("case", "a smartbeam.Case (from load(), paper_case(), ...)", case)
    over = _check.check_mapping("over", over)
    if not over:
        raise _check.input_error("over", 'give at least one axis ({"beam.aspect_ratio": [8, 10]})')
    axes = [_check.axis_words("over", key, values) for key, values in over.items()]
    compare = _check.check_choice("compare", compare, ("theory",), optional=True)
    threads = _check.check_int("threads", threads, optional=True, minimum=1, maximum=_MAX_THREADS)
    summary, columns = _call(case._native.sweep, axes, compare, threads)
    out: Dict[str, Any] = {}
    for name, value in columns:
        if isinstance(value, bytes):
            out[name] = np.frombuffer(value, dtype="<f8")
        elif all(isinstance(v, bool) for v in value):
            out[name] = np.array(value, dtype=bool)
        else:
            out[name] = np.array(value, dtype=object)
    return out
