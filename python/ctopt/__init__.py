"""ctopt — continuous-time batch estimation on Lie groups (Sommer et al., JGCD 2015), from Python.

    import numpy as np, ctopt
    s = ctopt.Spline.load("attitude.json")                 # the spline file of `ctopt eval`
    q = s.evaluate(np.linspace(s.t_min, s.t_max, 10**6))   # (10**6, 4) quaternions [x, y, z, w]
    w = s.evaluate(t, what=["value", "omega_body"])        # dict of arrays

    data = ctopt.spacecraft.simulate(seed=1)               # Section IV: truth and readings
    est = ctopt.spacecraft.estimate(data, "spl6")          # the spline estimate, samples, summary
    res = ctopt.spacecraft.run("fig5", seeds=4)            # Section V: the results JSON as a dict
    imu = ctopt.imu.estimate(t, gyr, acc, mag)             # an IMU's orientation q_SE (N, 4)

Contents: Spline (Lie-group B-splines of the groups SPLINE_GROUPS, orders MIN_ORDER ... MAX_ORDER,
non-uniform knots), uniform_knots, the modules spacecraft and imu. Values are numpy arrays in the
coordinates of the spline file (S3 quaternions as [x, y, z, w], vector part first); see
docs/PYTHON.md and docs/CONVENTIONS.md. Errors: ValueError for bad input (the message of the C++
library or of the ctopt program), OSError for files, RuntimeError for a failed solve.
"""

from ._ctopt import MAX_ORDER, MIN_ORDER, QUANTITIES, SPLINE_GROUPS, Spline, __version__, uniform_knots
from . import imu, spacecraft

__all__ = ["Spline", "uniform_knots", "SPLINE_GROUPS", "QUANTITIES", "MIN_ORDER", "MAX_ORDER", "spacecraft",
           "imu", "__version__"]
