"""The package's exceptions (re-exported by ``smartbeam``; kept apart so that the argument
checks in ``_check`` can raise them)."""

from __future__ import annotations

from typing import Any, Dict, Optional


class SmartbeamError(Exception):
    """Any error raised by smartbeam. ``details`` holds what the library said."""

    def __init__(self, message: str, details: Optional[Dict[str, Any]] = None):
        super().__init__(message)
        self.details: Dict[str, Any] = details or {}
        self.message = message

    @property
    def key(self) -> Optional[str]:
        """The case key of the offending value (``beam.elements``), or the name of the
        offending argument of a function (``threads``, ``set['beam.elements']``), when
        known."""
        return self.details.get("key")

    @property
    def rule(self) -> Optional[str]:
        """The rule that was broken, in words."""
        return self.details.get("rule")

    @property
    def file(self) -> Optional[str]:
        """The case file (or the name of an in-memory case)."""
        return self.details.get("file")

    @property
    def line(self) -> Optional[int]:
        """1-based line of the offending text in the case file, when known."""
        return self.details.get("line")

    @property
    def column(self) -> Optional[int]:
        """1-based column of the offending text, when known."""
        return self.details.get("column")


class InputError(SmartbeamError, ValueError):
    """Bad input: a case file, key, value or argument that breaks a rule (the CLI's exit
    code 2). An argument of the wrong type is a ``TypeError`` instead."""


class NumericalError(SmartbeamError, RuntimeError):
    """A computation that failed or could not be certified accurate (the CLI's exit 1)."""


for _cls in (SmartbeamError, InputError, NumericalError):
    _cls.__module__ = "smartbeam"
del _cls
