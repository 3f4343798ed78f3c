"""Argument checks at the package's boundary.

Every public function checks each argument here before anything reaches the compiled core:
a value of the wrong type is a ``TypeError``, a value of the right type out of range an
:class:`~smartbeam.InputError` (``key`` the argument's name, ``rule`` the rule). Messages
start with the argument's name: ``threads: must be at least 1 (got 0)``.

Numbers are ``int``, ``float`` and the NumPy scalars (``np.float64``, ``np.int32``...);
``bool`` is not a number here, nor is a string, a list or an array. Integers are ``int``
and NumPy integers, not floats (``3.0`` is refused: say ``3``).
"""

from __future__ import annotations

import math
import numbers
import operator
import os
from collections.abc import Mapping, Sequence
from typing import Any, Dict, List, Optional

import numpy as np

from ._errors import InputError

_MISSING = object()


def _show(value: Any) -> str:
    try:
        text = repr(value)
    except Exception:  # a hostile __repr__ must not hide the real message
        text = f"<{type(value).__name__}>"
    return text if len(text) <= 60 else text[:57] + "..."


def _type_name(value: Any) -> str:
    cls = type(value)
    module = cls.__module__
    return cls.__name__ if module in ("builtins", None) else f"{module}.{cls.__qualname__}"


def type_error(name: str, expected: str, value: Any) -> TypeError:
    """``TypeError('name: must be <expected>, got <type> <value>')``."""
    return TypeError(f"{name}: must be {expected}, got {_type_name(value)} {_show(value)}")


def input_error(name: str, rule: str, value: Any = _MISSING) -> InputError:
    """``InputError('name: <rule> (got <value>)')`` with ``key`` and ``rule`` set."""
    got = "" if value is _MISSING else f" (got {_show(value)})"
    return InputError(f"{name}: {rule}{got}", {"key": name, "rule": rule})


def is_bool(value: Any) -> bool:
    return isinstance(value, (bool, np.bool_))


def is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not is_bool(value)


def check_bool(name: str, value: Any) -> bool:
    """``True`` or ``False`` (or a NumPy bool); not 0/1, not a string."""
    if not is_bool(value):
        raise type_error(name, "True or False", value)
    return bool(value)


def check_number(
    name: str,
    value: Any,
    *,
    optional: bool = False,
    positive: bool = False,
    minimum: Optional[float] = None,
    maximum: Optional[float] = None,
    unit: str = "",
) -> Optional[float]:
    """A finite real number (``int``, ``float``, NumPy scalar) as a float; ``None`` when
    ``optional``. ``positive``: > 0; ``minimum`` / ``maximum``: inclusive bounds."""
    if value is None and optional:
        return None
    if not is_number(value):
        expected = "a number (int or float)" + (" or None" if optional else "")
        raise type_error(name, expected, value)
    try:
        v = float(value)
    except OverflowError:
        raise input_error(name, "must be a finite number", value) from None
    unit = f" {unit}" if unit else ""
    if not math.isfinite(v):
        raise input_error(name, "must be finite", value)
    if positive and not v > 0:
        raise input_error(name, f"must be > 0{unit}", value)
    if minimum is not None and v < minimum:
        raise input_error(name, f"must be at least {minimum:g}{unit}", value)
    if maximum is not None and v > maximum:
        raise input_error(name, f"must be at most {maximum:g}{unit}", value)
    return v


def check_int(
    name: str,
    value: Any,
    *,
    optional: bool = False,
    minimum: Optional[int] = None,
    maximum: Optional[int] = None,
) -> Optional[int]:
    """An integer (``int`` or NumPy integer; not a float, not a bool) within the inclusive
    bounds; ``None`` when ``optional``."""
    if value is None and optional:
        return None
    if is_bool(value) or not isinstance(value, numbers.Integral):
        expected = "an integer" + (" or None" if optional else "")
        if isinstance(value, float) and math.isfinite(value) and value.is_integer():
            expected += f" (write {int(value)}, not {value!r})"
        raise type_error(name, expected, value)
    v = operator.index(value)
    if minimum is not None and v < minimum:
        raise input_error(name, f"must be at least {minimum}", value)
    if maximum is not None and v > maximum:
        raise input_error(name, f"must be at most {maximum}", value)
    return v


def check_text(name: str, value: str) -> str:
    """A ``str`` the core can read: UTF-8 (no lone surrogate) and without NUL."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        rule = "must be valid Unicode text (it holds a lone surrogate)"
        raise input_error(name, rule, value) from None
    if "\0" in value:
        raise input_error(name, "must not contain a NUL character", value)
    return value


def check_str(
    name: str, value: Any, *, optional: bool = False, nonempty: bool = False
) -> Optional[str]:
    """A ``str`` (``None`` when ``optional``) of valid text; ``nonempty``: not ``""`` nor
    blank."""
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise type_error(name, "a string" + (" or None" if optional else ""), value)
    if nonempty and not value.strip():
        raise input_error(name, "must not be empty", value)
    return check_text(name, value)


def check_choice(
    name: str, value: Any, choices: Sequence[str], *, optional: bool = False
) -> Optional[str]:
    """One of the strings ``choices`` (``None`` too when ``optional``)."""
    words = " or ".join(repr(c) for c in choices) + (" or None" if optional else "")
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise type_error(name, words, value)
    if value not in choices:
        raise input_error(name, f"must be {words}", value)
    return value


def check_path(name: str, value: Any) -> str:
    """The path of an existing file: a ``str`` or an ``os.PathLike`` (``pathlib.Path``)."""
    if not isinstance(value, (str, os.PathLike)):
        raise type_error(name, "a path (str or pathlib.Path)", value)
    path = os.fspath(value)
    if not isinstance(path, str):
        raise type_error(name, "a path as text (str or pathlib.Path), not bytes", value)
    if not path.strip():
        raise input_error(name, "must not be empty", value)
    check_text(name, path)
    if os.path.isdir(path):
        raise input_error(name, "is a directory, not a case file", path)
    if not os.path.exists(path):
        error = input_error(name, "no such file", path)
        error.details["file"] = path
        raise error
    return path


def check_mapping(name: str, value: Any, *, optional: bool = False) -> Dict[str, Any]:
    """A mapping with non-empty string keys, as a dict; ``{}`` for ``None`` when
    ``optional``."""
    if value is None and optional:
        return {}
    if not isinstance(value, Mapping):
        raise type_error(name, "a dict" + (" or None" if optional else ""), value)
    out = {}
    for key in value:
        if not isinstance(key, str):
            raise type_error(f"{name}: a key", "a string", key)
        if not key.strip():
            raise input_error(name, "keys must not be empty", key)
        check_text(f"{name}: a key", key)
        out[key] = value[key]
    return out


def check_size(name: str, value: Any) -> Optional[str]:
    """A size in bytes: ``None``, an integer >= 1, or a text such as ``"512M"``."""
    if value is None:
        return None
    if isinstance(value, str):
        return check_str(name, value, nonempty=True)
    if is_bool(value) or not isinstance(value, numbers.Integral):
        raise type_error(name, 'a size: an integer number of bytes or a text such as "512M"', value)
    return str(check_int(name, value, minimum=1))


def check_names(name: str, value: Any) -> Optional[List[str]]:
    """``None``, one name (a string) or a non-empty sequence (list, tuple) of names."""
    if value is None:
        return None
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, Sequence) or isinstance(value, (bytes, bytearray)):
        raise type_error(name, "None, a signal name or a list of signal names", value)
    if not value:
        raise input_error(name, "give at least one signal (or None for all of them)")
    for i, item in enumerate(value):
        if not isinstance(item, str):
            raise type_error(f"{name}[{i}]", "a signal name (a string)", item)
    return list(value)


def override_text(name: str, value: Any) -> str:
    """The TOML text of one override value: a number, a string, a bool, None (absent) or a
    list of them."""
    if value is None:
        return "none"
    if is_bool(value):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(operator.index(value))
    if isinstance(value, numbers.Real):
        return repr(check_number(name, value))
    if isinstance(value, str):
        import json

        return json.dumps(check_text(name, value), ensure_ascii=False)
    if isinstance(value, (list, tuple, np.ndarray)):
        if isinstance(value, np.ndarray):
            value = value.tolist()
        return "[" + ", ".join(override_text(f"{name}[{i}]", v) for i, v in enumerate(value)) + "]"
    raise type_error(name, "a number, a string, a bool, None or a list of them", value)


def overrides(name: str, value: Any) -> List[str]:
    """``set=``: ``None`` or a dict from case keys to values, as ``key=value`` texts."""
    sets = check_mapping(name, value, optional=True)
    return [f"{key}={override_text(f'{name}[{key!r}]', v)}" for key, v in sets.items()]


def plain_tables(name: str, value: Any) -> Any:
    """The data of ``from_dict``: dicts with string keys, lists, strings, bools, finite
    numbers; ``None`` means absent (dropped). NumPy scalars and arrays become plain."""
    if isinstance(value, Mapping):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise type_error(f"{name}: a key", "a string", key)
            check_text(f"{name}: a key", key)
            if item is not None:
                out[key] = plain_tables(f"{name}[{key!r}]", item)
        return out
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [plain_tables(f"{name}[{i}]", v) for i, v in enumerate(value) if v is not None]
    if is_bool(value):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return operator.index(value)
    if isinstance(value, numbers.Real):
        return check_number(name, value)
    if isinstance(value, str):
        return check_text(name, value)
    raise type_error(name, "a dict, a list, a string, a bool or a number", value)


def axis_words(name: str, key: str, values: Any) -> str:
    """One sweep axis as the command line's ``--over key=v1,v2``: a text (``"5:50:0.5"``,
    ``"off,on"``), one number, or a non-empty sequence / 1-D array of numbers, bools or
    words."""
    where = f"{name}[{key!r}]"
    if isinstance(values, str):
        check_str(where, values, nonempty=True)
        return f"{key}={values}"
    if is_number(values) or is_bool(values):
        values = [values]
    if isinstance(values, np.ndarray):
        if values.ndim != 1:
            shape = values.shape
            raise input_error(where, f"must be one-dimensional (got an array of shape {shape})")
        values = values.tolist()
    if not isinstance(values, (list, tuple, range)):
        raise type_error(where, "a list or 1-D array of values, one number, or a text", values)
    if len(values) == 0:
        raise input_error(where, "give at least one value")
    words = []
    for i, v in enumerate(values):
        if isinstance(v, str):
            check_str(f"{where}[{i}]", v, nonempty=True)
            if "," in v:
                raise input_error(f"{where}[{i}]", "a word must not contain ','", v)
            words.append(v)  # a word of the axis list, unquoted (off,on)
        elif is_bool(v) or is_number(v):
            words.append(override_text(f"{where}[{i}]", v))
        else:
            raise type_error(f"{where}[{i}]", "a number, a bool or a word (a string)", v)
    return f"{key}={','.join(words)}"
