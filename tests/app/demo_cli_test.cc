// Tests of `ctopt demo` (app/demo_command.cc): the tour prints its sections and rejects options.
#include <sstream>

#include <gtest/gtest.h>

#include "command.hpp"

namespace ctopt {
namespace {

TEST(DemoCommand, PrintsTheQuaternionSplineSection) {
  std::ostringstream out, err;
  EXPECT_EQ(app::run_demo({}, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("angular velocity"), std::string::npos) << out.str();
  std::ostringstream out2, err2;
  EXPECT_EQ(app::run_demo({"--nope"}, out2, err2), 2);
}

}  // namespace
}  // namespace ctopt
