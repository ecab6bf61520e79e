"""Result records of ctopt: dicts whose keys are also attributes, with a repr a person can read.

A record is a plain ``dict`` (so ``json``, ``pprint`` and ``**`` work, and a record can be built
by hand) whose keys can also be read as attributes (``data.truth.q``). Its repr names the record
type and shows arrays by shape and dtype instead of their numbers::

    SimulatedData(seed=0, truth=Truth(t=<array (7201,) float64>, q=<array (7201, 4) float64>, ...), ...)

Keys starting with an underscore (internal handles) are left out of the repr.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _short(value: Any) -> str:
    """A one-line description of a field's value."""
    if isinstance(value, np.ndarray):
        shape = "(" + ", ".join(str(n) for n in value.shape) + ("," if value.ndim == 1 else "") + ")"
        return f"<array {shape} {value.dtype}>"
    if isinstance(value, (list, tuple)) and len(value) > 8:
        return f"<{type(value).__name__} of {len(value)}>"
    if isinstance(value, str) and len(value) > 80:
        return repr(value[:77] + "...")
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, dict) and not isinstance(value, Record):
        return "{" + ", ".join(f"{k!r}: {_short(v)}" for k, v in value.items()) + "}"
    return repr(value)


class Record(dict):
    """A dict whose keys are also attributes; its repr abbreviates arrays (see module docstring)."""

    __slots__ = ()

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            fields = ", ".join(k for k in self if not k.startswith("_"))
            raise AttributeError(f"{type(self).__name__} has no field {name!r}; its fields: {fields}") from None

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | {k for k in self if not k.startswith("_")})

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={_short(v)}" for k, v in self.items() if not k.startswith("_"))
        return f"{type(self).__name__}({fields})"

    __str__ = __repr__

