"""ctopt — continuous-time batch estimation on Lie groups (Sommer et al., JGCD 2015), from Python.

    import numpy as np, ctopt
    s = ctopt.Spline.load("attitude.json")                 # the spline file of `ctopt eval`
    q = s.evaluate(np.linspace(s.t_min, s.t_max, 10**6))   # (10**6, 4) quaternions [x, y, z, w]
    w = s.evaluate(t, what=["value", "omega_body"])        # dict of arrays

Contents: Spline (Lie-group B-splines of the groups SPLINE_GROUPS, orders MIN_ORDER ... MAX_ORDER,
non-uniform knots) and uniform_knots. Values are numpy arrays in the
coordinates of the spline file (S3 quaternions as [x, y, z, w], vector part first); see
docs/PYTHON.md and docs/CONVENTIONS.md. Errors: ValueError for bad input (the message of the C++
library), OSError for files.
"""

from ._ctopt import MAX_ORDER, MIN_ORDER, QUANTITIES, SPLINE_GROUPS, Spline, __version__, uniform_knots

__all__ = ["Spline", "uniform_knots", "SPLINE_GROUPS", "QUANTITIES", "MIN_ORDER", "MAX_ORDER",
           "__version__"]
