"""Builds the extension module ctopt._ctopt with CMake from the checkout around this directory, for
`pip install --no-build-isolation ./python` (metadata in pyproject.toml, docs/PYTHON.md).

The CMake build is the project's own (CTOPT_BUILD_PYTHON=ON, no tests, benchmarks or examples,
Release) for the interpreter running pip; only the target ctopt_python is built. Environment:
  CMAKE_ARGS                  extra configure arguments, e.g. "-G Ninja -DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
  CMAKE_BUILD_PARALLEL_LEVEL  parallel build jobs (CMake's own variable)
  CTOPT_CMAKE_BUILD_DIR       the CMake build directory (default: under setuptools' build_temp)
"""

import os
import shlex
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
CHECKOUT = HERE.parent


class CMakeExtension(Extension):
    """An extension built by the CMake target ctopt_python."""

    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if not (CHECKOUT / "CMakeLists.txt").exists():
            raise RuntimeError(f"{CHECKOUT} is not the ctopt checkout: build from python/ inside a checkout")
        build_dir = Path(os.environ.get("CTOPT_CMAKE_BUILD_DIR", Path(self.build_temp).resolve() / "cmake"))
        configure = ["cmake", "-S", str(CHECKOUT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                     "-DCTOPT_BUILD_PYTHON=ON", "-DCTOPT_BUILD_TESTS=OFF", "-DCTOPT_BUILD_BENCH=OFF",
                     "-DCTOPT_BUILD_EXAMPLES=OFF", f"-DPython_EXECUTABLE={sys.executable}"]
        configure += shlex.split(os.environ.get("CMAKE_ARGS", ""))
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "ctopt_python"], check=True)
        built = list((build_dir / "python" / "ctopt").glob("_ctopt*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one module _ctopt*.so in {build_dir / 'python' / 'ctopt'}, found {built}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        self.copy_file(str(built[0]), str(target))


setup(ext_modules=[CMakeExtension("ctopt._ctopt")], cmdclass={"build_ext": CMakeBuild})
