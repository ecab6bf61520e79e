// The spacecraft model from a JSON file (ctopt/spacecraft/model_file.hpp).
#include "ctopt/spacecraft/model_file.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/core/json.hpp"

namespace ctopt::spacecraft {

namespace {

[[noreturn]] void fail(const std::string& source, const JsonValue& at, const std::string& what) {
  throw ParseError(source + ":" + std::to_string(at.line()) + ":" + std::to_string(at.column()) + ": " + what);
}

double number(const std::string& source, const JsonValue& v, const std::string& name) {
  if (!v.is_number())
    fail(source, v, name + ": a " + std::string(json_type_name(v.type())) + ", expected a number");
  return v.as_number();
}

Eigen::Matrix3d inertia(const std::string& source, const JsonValue& v) {
  const std::string expected = "expected 3 numbers (the diagonal) or 3 rows of 3 numbers, kg m^2";
  if (!v.is_array() || v.as_array().size() != 3) fail(source, v, "inertia: " + expected);
  const JsonValue::Array& a = v.as_array();
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  if (a[0].is_number()) {
    for (int i = 0; i < 3; ++i) m(i, i) = number(source, a[i], "inertia[" + std::to_string(i) + "]");
  } else {
    for (int i = 0; i < 3; ++i) {
      if (!a[i].is_array() || a[i].as_array().size() != 3) fail(source, a[i], "inertia[" + std::to_string(i) + "]: " + expected);
      for (int j = 0; j < 3; ++j)
        m(i, j) = number(source, a[i].as_array()[j], "inertia[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  }
  const bool symmetric = (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * m.cwiseAbs().maxCoeff();
  if (!symmetric || m.llt().info() != Eigen::Success)
    fail(source, v, "inertia: " + format_values(m) + ", expected a symmetric positive-definite matrix (kg m^2)");
  return m;
}

}  // namespace

SpacecraftModel parse_model_json(std::string_view text, const std::string& source) {
  const JsonValue doc = parse_json(text, source);
  if (!doc.is_object())
    fail(source, doc, "a " + std::string(json_type_name(doc.type())) +
                          ", expected an object with inertia, thruster_factor, torque_noise_density");
  SpacecraftModel model;
  for (const auto& [key, value] : doc.as_object()) {
    if (key == "inertia") {
      model.inertia = inertia(source, value);
    } else if (key == "thruster_factor") {
      model.thruster_factor = number(source, value, key);
      if (!(model.thruster_factor >= 0.0))
        fail(source, value, key + ": " + format_double(model.thruster_factor) + ", expected a number >= 0");
    } else if (key == "torque_noise_density") {
      model.torque_noise_density = number(source, value, key);
      if (!(model.torque_noise_density > 0.0))
        fail(source, value, key + ": " + format_double(model.torque_noise_density) + ", expected a number > 0 (N m/sqrt(s))");
    } else {
      fail(source, value, "unknown member '" + key + "', expected inertia, thruster_factor or torque_noise_density");
    }
  }
  return model;
}

SpacecraftModel load_model_file(const std::string& path) { return parse_model_json(read_text_file(path), path); }

}  // namespace ctopt::spacecraft
