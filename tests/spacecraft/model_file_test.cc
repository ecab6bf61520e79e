// Tests of the spacecraft model file (ctopt/spacecraft/model_file.hpp).
#include <gtest/gtest.h>

#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/spacecraft/model_file.hpp"

namespace ctopt::spacecraft {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_model_json(text, "model.json");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, MissingMembersKeepThePapersValues) {
  const SpacecraftModel m = parse_model_json("{}", "model.json");
  const SpacecraftModel paper;
  EXPECT_EQ(m.inertia, paper.inertia);
  EXPECT_EQ(m.thruster_factor, paper.thruster_factor);
  EXPECT_EQ(m.torque_noise_density, paper.torque_noise_density);
}

TEST(ModelFile, DiagonalFullMatrixAndScalars) {
  const SpacecraftModel d = parse_model_json(R"({"inertia": [1, 2, 3], "thruster_factor": 0.5,
                                                 "torque_noise_density": 2e-6})",
                                             "model.json");
  EXPECT_EQ(d.inertia, Eigen::Matrix3d(Eigen::Vector3d(1, 2, 3).asDiagonal()));
  EXPECT_EQ(d.thruster_factor, 0.5);
  EXPECT_EQ(d.torque_noise_density, 2e-6);
  const SpacecraftModel f = parse_model_json(R"({"inertia": [[10, 1, 0], [1, 20, 0], [0, 0, 30]]})", "model.json");
  EXPECT_EQ(f.inertia(0, 1), 1.0);
  EXPECT_EQ(f.inertia(1, 0), 1.0);
  EXPECT_EQ(f.inertia(2, 2), 30.0);
}

TEST(ModelFile, ErrorsNameThePositionAndTheMember) {
  EXPECT_NE(error_of("[1]").find("model.json:1:1: a array, expected an object"), std::string::npos) << error_of("[1]");
  EXPECT_NE(error_of(R"({"inertia": [1, 2]})").find("model.json:1:13: inertia: expected 3 numbers"), std::string::npos);
  EXPECT_NE(error_of(R"({"inertia": [[1, 0, 0], [0, 1], [0, 0, 1]]})").find("model.json:1:25: inertia[1]: expected"),
            std::string::npos)
      << error_of(R"({"inertia": [[1, 0, 0], [0, 1], [0, 0, 1]]})");
  EXPECT_NE(error_of(R"({"inertia": [1, "2", 3]})").find("model.json:1:17: inertia[1]: a string, expected a number"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"inertia": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]})")
                .find("expected a symmetric positive-definite matrix (kg m^2)"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"inertia": [1, 0, 1]})").find("expected a symmetric positive-definite"), std::string::npos);
  EXPECT_NE(error_of(R"({"thruster_factor": -1})").find("model.json:1:21: thruster_factor: -1, expected a number >= 0"),
            std::string::npos)
      << error_of(R"({"thruster_factor": -1})");
  EXPECT_NE(error_of(R"({"torque_noise_density": 0})").find("torque_noise_density: 0, expected a number > 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"mass": 1})").find("unknown member 'mass', expected inertia, thruster_factor or"),
            std::string::npos);
  EXPECT_NE(error_of("{").find("model.json"), std::string::npos);
}

TEST(ModelFile, MissingFileNamesThePath) {
  try {
    load_model_file("/nonexistent/model.json");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace ctopt::spacecraft
