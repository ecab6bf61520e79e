/// \file
/// ctopt/spacecraft/model_file.hpp — the spacecraft model (SpacecraftModel, model.hpp) from a JSON
/// file, for the dynamics-based estimators on telemetry (`ctopt attitude estimate --model FILE`).
///
///     {"inertia": [27, 17, 25],                 kg m², the diagonal, or the full 3 × 3 matrix
///                                                [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]
///      "thruster_factor": 0,                    f_τ of Eq. (61): the known torque is the paper's
///                                                sinusoidal thruster torque times f_τ (0 = none)
///      "torque_noise_density": 1e-6}            σ of Q_d = σ² 1 (Eq. 53), N m /√s
///
/// Every member is optional (a missing one keeps the paper's value: SpacecraftModel's defaults);
/// another member is an error. The inertia must be finite, symmetric and positive definite; the
/// thruster factor finite and >= 0; the noise density finite and > 0. Errors throw
/// ctopt::ParseError "<source>:<line>:<column>: <member>: <what>, expected <what>".
#pragma once

#include <string>
#include <string_view>

#include "ctopt/spacecraft/model.hpp"

namespace ctopt::spacecraft {

/// Parses a model file's text (see header); `source` starts every error message.
SpacecraftModel parse_model_json(std::string_view text, const std::string& source);

/// Reads and parses the model file at `path` (errors name the path).
SpacecraftModel load_model_file(const std::string& path);

}  // namespace ctopt::spacecraft
