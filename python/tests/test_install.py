"""`cmake --install` puts the package where Debian's python3 finds it (README, docs/PYTHON.md): the
component python of this build installed into a temporary prefix is importable with
PYTHONPATH=<prefix>/CTOPT_PYTHON_INSTALL_DIR, from there and not from the build tree, and that
directory under /usr/local is on the interpreter's default path.

Environment (set by python/CMakeLists.txt): CTOPT_BUILD_DIR, the CMake build; CTOPT_PYTHON_INSTALL_DIR,
its install directory relative to the prefix; CTOPT_CMAKE, the cmake that configured it (default: cmake).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

BUILD_DIR = os.environ.get("CTOPT_BUILD_DIR")
INSTALL_DIR = os.environ.get("CTOPT_PYTHON_INSTALL_DIR")
CMAKE = os.environ.get("CTOPT_CMAKE", "cmake")

pytestmark = pytest.mark.skipif(BUILD_DIR is None or INSTALL_DIR is None,
                                reason="CTOPT_BUILD_DIR and CTOPT_PYTHON_INSTALL_DIR are set by CTest only")


def clean_environment(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONUSERBASE")}
    env.update(PYTHONNOUSERSITE="1", **extra)
    return env


def test_default_install_dir_is_on_the_interpreters_path():
    # What a plain `python3` (no PYTHONPATH) searches; the default prefix of cmake --install is /usr/local.
    r = subprocess.run([sys.executable, "-c", "import sys; print('\\n'.join(sys.path))"], env=clean_environment(),
                       capture_output=True, text=True, check=True)
    path = [Path(p) for p in r.stdout.splitlines()]
    assert INSTALL_DIR == f"lib/python{sys.version_info.major}.{sys.version_info.minor}/dist-packages"
    if sys.executable.startswith("/usr/bin/python3"):  # Debian's interpreter (the build's default)
        assert Path("/usr/local") / INSTALL_DIR in path, path


def test_installed_package_imports_from_the_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    r = subprocess.run([CMAKE, "--install", BUILD_DIR, "--prefix", str(prefix), "--component", "python"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    package = prefix / INSTALL_DIR / "ctopt"
    for name in ("__init__.py", "__init__.pyi", "spacecraft.py", "imu.py", "_ctopt.pyi", "py.typed"):
        assert (package / name).is_file(), name
    assert len(list(package.glob("_ctopt*.so"))) == 1
    code = ("import ctopt, numpy as np; print(ctopt.__file__); "
            "k = ctopt.uniform_knots(0.0, 4.0, 4, segments=4); "
            "s = ctopt.Spline('R3', 4, k, np.arange(21.0).reshape(7, 3)); print(s.evaluate([2.0])[0].tolist())")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env=clean_environment(PYTHONPATH=str(prefix / INSTALL_DIR)))
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert Path(lines[0]) == package / "__init__.py"
    assert lines[1] == "[9.0, 10.0, 11.0]"  # the middle vertex's neighbourhood: a cubic B-spline of a line
