// ctopt/solver/robust_loss_kind.hpp: names of the robust losses.
#include "ctopt/solver/robust_loss_kind.hpp"

#include <cmath>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt {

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

std::shared_ptr<const LossFunction> make_robust_loss(RobustLoss kind, double c) {
  if (kind == RobustLoss::kNone) return nullptr;
  if (!std::isfinite(c) || !(c > 0.0)) {
    throw InvalidArgument("robust loss " + to_string(kind) + ": scale " + format_double(c) +
                          ", expected a finite number > 0");
  }
  if (kind == RobustLoss::kHuber) return std::make_shared<HuberLoss>(c);
  return std::make_shared<CauchyLoss>(c);
}

}  // namespace ctopt
