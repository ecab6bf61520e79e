# Type stubs of the package ctopt (docs/PYTHON.md).
from . import imu as imu
from . import spacecraft as spacecraft
from ._ctopt import MAX_ORDER as MAX_ORDER
from ._ctopt import MIN_ORDER as MIN_ORDER
from ._ctopt import QUANTITIES as QUANTITIES
from ._ctopt import SPLINE_GROUPS as SPLINE_GROUPS
from ._ctopt import Spline as Spline
from ._ctopt import __version__ as __version__
from ._ctopt import uniform_knots as uniform_knots
