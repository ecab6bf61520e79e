// The spacecraft estimators' robust loss names (ctopt/spacecraft/robust_loss.hpp).
#include "ctopt/spacecraft/robust_loss.hpp"

#include "ctopt/core/error.hpp"

namespace ctopt::spacecraft {

std::string to_string(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kCauchy: return "cauchy";
    case RobustLoss::kNone: break;
  }
  return "none";
}

RobustLoss parse_robust_loss(const std::string& text) {
  if (text == "none") return RobustLoss::kNone;
  if (text == "huber") return RobustLoss::kHuber;
  if (text == "cauchy") return RobustLoss::kCauchy;
  throw InvalidArgument("robust loss '" + text + "', expected none, huber or cauchy");
}

}  // namespace ctopt::spacecraft
