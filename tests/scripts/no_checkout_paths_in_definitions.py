#!/usr/bin/env python3
"""Fails, naming the object and the definition, on a compile definition (-DNAME=VALUE) whose value
holds the checkout's or the build folder's absolute path.

Why: ccache (CCACHE_BASEDIR, scripts/build-env.sh) makes the include and source paths of a command
line relative to the checkout, but not the text of a -D value. An object with such a definition
differs from clone to clone and is compiled again in every fresh clone, which is what every CI run
is: four of them cost 56 s of compile in each warm run until bedb96f (docs/BUILDING.md, "Objects
that named the checkout"). Put such a path in a small generated source of its own instead
(app/build_paths.hpp, tests/app/cli_paths.hpp).

Usage: no_checkout_paths_in_definitions.py COMPILE_COMMANDS.json SOURCE_DIR BUILD_DIR
(exit 0 clean, 1 on a finding, 2 on a usage error or an unreadable file).
"""
import json
import os
import shlex
import sys


def definitions(entry):
    """The -D arguments of one compile_commands.json entry, as NAME=VALUE strings."""
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    out = []
    for i, a in enumerate(args):
        if a == "-D" and i + 1 < len(args):
            out.append(args[i + 1])
        elif a.startswith("-D") and len(a) > 2:
            out.append(a[2:])
    return out


def main(argv):
    if len(argv) != 4:
        print("usage: no_checkout_paths_in_definitions.py COMPILE_COMMANDS.json SOURCE_DIR BUILD_DIR",
              file=sys.stderr)
        return 2
    path, roots = argv[1], [os.path.realpath(argv[2]), os.path.realpath(argv[3])]
    try:
        with open(path, encoding="utf-8") as f:
            entries = json.load(f)
    except (OSError, ValueError) as e:
        print(f"no_checkout_paths_in_definitions: cannot read '{path}': {e}", file=sys.stderr)
        return 2
    if not isinstance(entries, list):
        print(f"no_checkout_paths_in_definitions: '{path}' is not a list of compile commands", file=sys.stderr)
        return 2
    found = 0
    for entry in entries:
        for d in definitions(entry):
            _, _, value = d.partition("=")
            if any(r in value for r in roots):
                print(f"{entry.get('file', '?')}: -D{d} holds an absolute path of the checkout or the build "
                      "folder; such an object never comes from ccache in another clone")
                found += 1
    if found:
        print(f"no_checkout_paths_in_definitions: {found} definition(s) in {path}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
