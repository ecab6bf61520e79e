"""The package's surface: the type stubs (.pyi) match the runtime, every public function has a
docstring with units and shapes, and the records read well."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import numpy as np

import ctopt
from ctopt import imu, spacecraft
from ctopt._records import Record

PACKAGE = Path(ctopt.__file__).parent


def stub_functions(name):
    tree = ast.parse((PACKAGE / name).read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = node
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    out[f"{node.name}.{item.name}"] = item
    return out


def stub_parameters(node):
    a = node.args
    return [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs]


def test_module_stubs_match_the_signatures():
    for module, stub in ((spacecraft, "spacecraft.pyi"), (imu, "imu.pyi")):
        functions = stub_functions(stub)
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj):
                assert name in functions, f"{stub} has no {name}"
                assert stub_parameters(functions[name]) == list(inspect.signature(obj).parameters), name


def test_compiled_stub_matches_the_class():
    functions = stub_functions("_ctopt.pyi")
    for name in ("evaluate", "save", "load", "fit", "group", "order", "knots", "control_vertices", "t_min", "t_max",
                 "num_control_vertices", "vertex_size"):
        assert f"Spline.{name}" in functions and hasattr(ctopt.Spline, name)
    assert stub_parameters(functions["Spline.fit"])[:5] == ["group", "order", "knots", "times", "samples"]
    assert stub_parameters(functions["uniform_knots"]) == ["t_begin", "t_end", "order", "spacing", "segments"]
    exported = {n.asname for n in ast.parse((PACKAGE / "__init__.pyi").read_text()).body for n in n.names}
    assert exported == set(ctopt.__all__)
    assert (PACKAGE / "py.typed").exists()


def test_docstrings_say_units_and_shapes():
    evaluate = ctopt.Spline.evaluate.__doc__
    assert "shape (N, 3)" in evaluate and "rad/s" in evaluate and "(N,)" in evaluate
    for f in (ctopt.Spline, ctopt.Spline.fit, ctopt.Spline.load, ctopt.Spline.save, ctopt.uniform_knots,
              spacecraft.simulate, spacecraft.estimate, spacecraft.run, spacecraft.made, imu.estimate, imu.simulate):
        assert f.__doc__ and len(f.__doc__) > 200 or f in (ctopt.Spline.save, ctopt.Spline.load), f
    assert "(default: 0.2)" in spacecraft.run.__doc__ and "HOURS" in spacecraft.run.__doc__
    assert f"(default: {imu.DEFAULTS['gyro_noise_density']!r})" in imu.estimate.__doc__
    assert "rad/s/sqrt(Hz)" in imu.estimate.__doc__
    for name in ("Spline.evaluate", "Spline.fit"):
        obj = ctopt.Spline.evaluate if name == "Spline.evaluate" else ctopt.Spline.fit
        assert obj.__doc__.splitlines()[0].startswith(obj.__name__ + "(")  # pybind's signature line


def test_records():
    r = spacecraft.Truth(t=np.zeros(3), q=np.zeros((3, 4)))
    assert isinstance(r, dict) and isinstance(r, Record) and r.q is r["q"]
    assert repr(r) == "Truth(t=<array (3,) float64>, q=<array (3, 4) float64>)"
    try:
        r.omega
    except AttributeError as e:
        assert str(e) == "Truth has no field 'omega'; its fields: t, q"
    else:
        raise AssertionError("no AttributeError")
    assert "q" in dir(r)
