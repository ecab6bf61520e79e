"""Shared fixtures of the pytest suite of the Python package (python/CMakeLists.txt runs each file as
the CTest test python.<file>, with PYTHONPATH at the build tree's package).

Environment: CTOPT_CLI, the ctopt program of the same build (the tests compare with it);
CTOPT_SOURCE_DIR, the checkout (for docs/PYTHON.md). Both default to the paths of a build in
build/release of this checkout.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("CTOPT_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = Path(os.environ.get("CTOPT_CLI", SOURCE_DIR / "build" / "release" / "app" / "ctopt"))


class Cli:
    """Runs the ctopt program."""

    path = CLI

    def __call__(self, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        r = subprocess.run([str(self.path), *args], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"ctopt {' '.join(args)} exited {r.returncode}: {r.stderr}")
        return r

    def usage_error(self, command: str, *args: str) -> str:
        """The message `ctopt <command> ARGS` prints for a usage error (exit 2), without its prefix."""
        r = self(command, *args, check=False)
        assert r.returncode == 2, f"ctopt {command} {' '.join(args)}: exit {r.returncode}, expected 2: {r.stderr}"
        prefix = f"ctopt {command}: "
        line = r.stderr.rstrip("\n")
        assert line.startswith(prefix) and "\n" not in line, r.stderr
        return line[len(prefix):]


@pytest.fixture(scope="session")
def cli() -> Cli:
    if not CLI.exists():
        pytest.fail(f"the ctopt program {CLI} does not exist (set CTOPT_CLI)")
    return Cli()
