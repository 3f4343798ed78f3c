"""Type stubs of the smartbeam Python package (fields of the results included, so that an
editor completes them). ``float`` arguments take ints and NumPy scalars too (not bool);
``int`` arguments take NumPy integers (not float, not bool); ``Case`` objects come from
``load``, ``paper_case``, ``from_toml`` or ``from_dict``."""

import os
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Array = npt.NDArray[np.float64]

class SmartbeamError(Exception):
    message: str
    details: Dict[str, Any]
    @property
    def key(self) -> Optional[str]: ...
    @property
    def rule(self) -> Optional[str]: ...
    @property
    def file(self) -> Optional[str]: ...
    @property
    def line(self) -> Optional[int]: ...
    @property
    def column(self) -> Optional[int]: ...

class InputError(SmartbeamError, ValueError): ...
class NumericalError(SmartbeamError, RuntimeError): ...

class Result:
    @property
    def case(self) -> Dict[str, Any]: ...
    @property
    def status(self) -> str: ...
    def as_dict(self) -> Dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...

class Section(Result):
    section: Dict[str, Any]
    length: float
    sensor_capacitances: List[float]

class Modes(Result):
    mode_shapes: List[Dict[str, Any]]
    frequencies_hz: _Array
    angular_frequencies: _Array
    x: Optional[_Array]
    deflection: Optional[_Array]
    rotation: Optional[_Array]
    max_residual: float

class Statics(Result):
    load: Dict[str, float]
    tip_deflection: float
    tip_rotation: float
    tip_slope: float
    sensor_charges: List[float]
    sensor_voltages: List[float]
    displacements: List[float]
    shape: List[Dict[str, float]]

class History:
    t: _Array
    tip_deflection: _Array
    tip_rotation: _Array
    voltage: _Array
    energy: _Array
    energy_rate: _Array
    sensor_voltages: _Array
    sensor_currents: _Array
    channel_voltages: _Array
    sensor_channels: _Array
    def __len__(self) -> int: ...

class Simulation(Result):
    law: str
    gain: float
    saturation: Optional[float]
    method: str
    peak_voltage: float
    peak_voltage_time: float
    peak_voltage_frequency: Optional[float]
    peak_voltage_channel: Optional[int]
    channel_gains: List[float]
    channel_peak_voltages: List[float]
    peak_window: float
    initial_tip_deflection: float
    settling_time: Optional[float]
    settling: str
    peak_voltage_error: Optional[float]
    peak_voltage_data_error: Optional[float]
    tip_deflection_error: Optional[float]
    horizon: float
    growing_tip_component: Optional[List[float]]
    stability: Dict[str, Any]
    history: Optional[History]
    @property
    def stable(self) -> bool: ...

class Stability(Result):
    eigenvalues: npt.NDArray[np.complex128]
    error_bounds: _Array
    max_real_part: float
    max_real_part_error: float
    stable: bool
    verdict: str
    gain: float
    calibration: Optional[Dict[str, Any]]
    basis: str
    signs: List[str]
    growing_modes: List[List[float]]
    undecided_modes: int
    least_damped: Dict[str, float]
    least_stable: Dict[str, float]
    eigen_residual: float

class StateSpace(Result):
    A: _Array
    B: _Array
    C: _Array
    D: _Array
    x0: _Array
    states: List[str]
    inputs: List[str]
    outputs: List[str]
    channels: List[str]
    channel_gains: List[float]
    kind: str
    coordinates: str
    law: str
    gain: Optional[float]
    def to_control(self, name: Optional[str] = None) -> Any: ...

class Case:
    def __init__(self, native: Any) -> None: ...
    def summary(self) -> Dict[str, Any]: ...
    def with_set(self, set: Mapping[str, Any]) -> Case: ...
    def with_limits(
        self,
        memory: Optional[Union[str, int]] = None,
        time: Optional[float] = None,
        output: Optional[Union[str, int]] = None,
    ) -> Case: ...
    def section(self) -> Section: ...
    def modal(self, modes: int = 6, shapes: bool = True) -> Modes: ...
    def statics(
        self,
        tip_load: Optional[float] = None,
        voltage: Union[
            None, float, Sequence[float], npt.NDArray[Any], Mapping[Union[int, str], float]
        ] = None,
        force: Optional[float] = None,
        x: Optional[float] = None,
        position: Optional[float] = None,
    ) -> Statics: ...
    def simulate(self, history: bool = True) -> Simulation: ...
    def stability(self) -> Stability: ...
    def state_space(
        self,
        loop: Literal["open", "closed"] = "closed",
        inputs: Optional[Union[str, Sequence[str]]] = None,
        outputs: Optional[Union[str, Sequence[str]]] = None,
        coordinates: Literal["modal", "physical"] = "modal",
    ) -> StateSpace: ...

def load(path: Union[str, os.PathLike[str]], set: Optional[Mapping[str, Any]] = None) -> Case: ...
def paper_case(set: Optional[Mapping[str, Any]] = None) -> Case: ...
def from_toml(text: str, name: str = "<string>", set: Optional[Mapping[str, Any]] = None) -> Case: ...
def from_dict(
    tables: Mapping[str, Any], name: str = "<dict>", set: Optional[Mapping[str, Any]] = None
) -> Case: ...
def sweep(
    case: Case,
    over: Mapping[str, Union[str, float, Sequence[Union[float, bool, str]], npt.NDArray[Any]]],
    compare: Optional[Literal["theory"]] = None,
    threads: Optional[int] = None,
) -> Dict[str, np.ndarray]: ...
