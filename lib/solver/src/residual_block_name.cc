#include "ctopt/solver/residual_block_name.hpp"

namespace ctopt {

std::string ReadingTimeNamer::name(std::int64_t key) const {
  return prefix_ + format_double(ResidualBlockName::key_as_double(key)) + suffix_;
}

}  // namespace ctopt
