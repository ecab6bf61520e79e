"""Keyword settings as command-line arguments, so that ctopt's own option code checks them.

The settings of ``ctopt.spacecraft`` and ``ctopt.imu`` are the options of ``ctopt attitude`` and
``ctopt imu``, with ``_`` for ``-`` (``sensor_period=2`` is ``--sensor-period 2``) and the same
units. :func:`arguments` turns the keywords given into ``--flag=value`` arguments that the C++
parser of the command reads (``app/command_settings.hpp``): a bad value or an unknown keyword then
raises ``ValueError`` with the message the command prints. Numbers are written exactly (``repr``
of a float is the shortest text that reads back to the same double), lists are joined by commas.
"""

from __future__ import annotations

import inspect
import numbers
from collections.abc import Mapping
from typing import Any


def flag(keyword: str) -> str:
    """The command-line flag of a keyword: ``sensor_period`` -> ``--sensor-period``."""
    return "--" + keyword.replace("_", "-")


def text(value: Any) -> str:
    """The command-line text of a keyword's value (exact for numbers)."""
    if isinstance(value, (bool, str)):
        return str(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, (list, tuple)):
        return ",".join(text(v) for v in value)
    return str(value)


def arguments(settings: Mapping[str, Any], allowed: Mapping[str, str], *, function: str, command: str,
              other_options: tuple[str, ...] = ()) -> list[str]:
    """The ``ctopt <command>`` arguments of the keyword `settings`.

    `allowed` maps every keyword the function takes to ``"value"`` (an option with a value) or
    ``"flag"`` (an option without one: True gives it, False leaves it out). A value None leaves the
    setting at its default. A keyword that is one of `other_options` (options of the command that
    the function does not take) raises ValueError here; any other unknown keyword is handed to the
    command's parser, which rejects it with its own message ("unknown option '--x' ...").
    """
    args: list[str] = []
    for key, value in settings.items():
        if key not in allowed:
            if key in other_options:
                raise ValueError(
                    f"{function}: '{key}' is the option {flag(key)} of ctopt {command}, which {function} does not "
                    f"take; its keywords: {', '.join(allowed)}")
            args.append(f"{flag(key)}={text(value)}")
            continue
        if value is None:
            continue
        if allowed[key] == "flag":
            if value is True:
                args.append(flag(key))
            elif value is not False:
                raise ValueError(f"{flag(key)} {value!r}: not True or False, expected True or False ({key} is a switch)")
            continue
        args.append(f"{flag(key)}={text(value)}")
    return args


def signature(positional: list[inspect.Parameter], keywords: Mapping[str, Any]) -> inspect.Signature:
    """A signature with the given positional parameters and keyword-only parameters with defaults
    (what ``help()`` shows for a function that takes ``**settings``)."""
    params = list(positional)
    params += [inspect.Parameter(k, inspect.Parameter.KEYWORD_ONLY, default=v) for k, v in keywords.items()]
    return inspect.Signature(params)


def describe(table: list[tuple[str, str]], defaults: Mapping[str, Any]) -> str:
    """The keyword list of a docstring: ``name  description (default: value)`` per line."""
    width = max(len(name) for name, _ in table) + 2
    lines = []
    for name, description in table:
        default = defaults.get(name)
        shown = "" if default is None else f" (default: {text(default)})"
        first, *rest = (description + shown).split("\n")
        lines.append(f"    {name.ljust(width)}{first}")
        lines += [f"    {' ' * width}{line}" for line in rest]
    return "\n".join(lines)
