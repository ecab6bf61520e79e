# Type stubs of ctopt.imu (python/ctopt/imu.py). The keyword settings are the options of
# `ctopt imu` (units as there); `...` defaults are those of ctopt.imu.DEFAULTS.
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from ._records import Record

_Array = npt.NDArray[np.float64]
_Number = float | int | str

DEFAULTS: Mapping[str, Any]
SIMULATION_DEFAULTS: Mapping[str, Any]

class ImuEstimate(Record):
    method: str
    t: _Array
    q: _Array
    gyro_bias: _Array
    dip_angle: float
    windows: int
    iterations: int
    converged: bool
    downweighted_accel: int
    downweighted_mag: int
    data_report: str
    dropped: list[int]

class ImuRecording(Record):
    t: _Array
    gyr: _Array
    acc: _Array
    mag: _Array
    q: _Array
    gyro_bias: _Array
    in_motion: npt.NDArray[np.bool_]
    disturbed: npt.NDArray[np.bool_]

def estimate(t: npt.ArrayLike, gyr: npt.ArrayLike, acc: npt.ArrayLike, mag: npt.ArrayLike | None = None, *,
             progress: Callable[[int, int], Any] | None = None, method: str = ...,
             gyro_noise_density: _Number = ..., gyro_bias_walk: _Number = ..., accel_noise: _Number = ...,
             mag_noise: _Number = ..., initial_bias_sigma: _Number = ..., order: int = ...,
             knot_spacing: _Number = ..., bias_knot_spacing: _Number = ..., loss: str = ...,
             accel_loss_scale: _Number = ..., mag_loss_scale: _Number = ..., accel_norm_tolerance: _Number = ...,
             bearing_rate: _Number = ..., window_length: _Number = ..., window_overlap: _Number = ...,
             max_iterations: int = ..., threads: int = ..., beta: _Number = ..., zeta: _Number = ...,
             no_mag: bool = ..., bad_samples: str = ...) -> ImuEstimate: ...

def simulate(*, duration: float = ..., rate: float = ..., seed: int = ..., rest_duration: float = ...,
             motion_duration: float = ..., max_rate: float = ..., gyro_noise_density: float = ...,
             gyro_bias_offset: float = ..., gyro_bias_walk: float = ..., accel_noise: float = ...,
             gravity: float = ..., mag_noise: float = ..., field_strength: float = ..., dip: float = ...,
             field_inhomogeneity: float = ..., magnetic_disturbance: bool = ..., disturbance_angle: float = ...,
             disturbance_duration: float = ..., acceleration_bursts: bool = ...,
             burst_acceleration: float = ...) -> ImuRecording: ...
