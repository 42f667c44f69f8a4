"""An .ini option's declaration, for the toolkit's table (evorobotpy.config) and for the
options an optimizer declares of its own (evorobotpy.optimizer). Plain: no numpy, so
the command line can read its options before it limits BLAS threads."""
from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

OPTION_TYPE_NAMES = {int: "integer", float: "number", str: "text", bool: "0 or 1"}


@dataclasses.dataclass(frozen=True)
class Option:
    """An .ini option: its name (any case in the file), type (int, float, str or bool),
    default (None: required), one-line meaning and, optionally, a check of its value
    (`check(value)` false refuses it, with `requirement` saying why, e.g. "must be
    positive")."""
    name: str
    type: type
    default: Any
    help: str
    check: Callable[[Any], bool] | None = None
    requirement: str = ""

    @property
    def type_name(self) -> str:
        return OPTION_TYPE_NAMES[self.type]

    @property
    def default_text(self) -> str:
        """The default as the guide and es.py's help write it."""
        if self.default is None:
            return "required"
        if self.default == "":
            return "(empty)"
        if self.type is float:
            return f"{self.default:g}"
        if self.type is bool:
            return str(int(self.default))
        return str(self.default)
