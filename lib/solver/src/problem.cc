#include "ctopt/solver/problem.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "capacity_bytes.hpp"

namespace ctopt {

Problem::Problem() = default;
Problem::~Problem() = default;
Problem::Problem(Problem&&) noexcept = default;
Problem& Problem::operator=(Problem&&) noexcept = default;

const Problem::ParameterInfo& Problem::parameter(ParameterBlockId id) const {
  if (id.index < 0 || id.index >= num_parameter_blocks()) {
    throw InvalidArgument("Problem: unknown parameter block id " + std::to_string(id.index) +
                          " (the problem has " + std::to_string(num_parameter_blocks()) +
                          " parameter blocks, valid ids 0.." +
                          std::to_string(num_parameter_blocks() - 1) + ")");
  }
  return parameters_[static_cast<std::size_t>(id.index)];
}

Problem::ParameterInfo& Problem::parameter(ParameterBlockId id) {
  return const_cast<ParameterInfo&>(static_cast<const Problem&>(*this).parameter(id));
}

const Problem::ResidualInfo& Problem::residual(ResidualBlockId id) const {
  if (id.index < 0 || id.index >= num_residual_blocks()) {
    throw InvalidArgument("Problem: unknown residual block id " + std::to_string(id.index) +
                          " (the problem has " + std::to_string(num_residual_blocks()) +
                          " residual blocks)");
  }
  return residuals_[static_cast<std::size_t>(id.index)];
}

ParameterBlockId Problem::add_parameter_block(double* values, int ambient_size,
                                              std::shared_ptr<const Manifold> manifold) {
  const std::string where =
      "Problem::add_parameter_block (would be block " + std::to_string(num_parameter_blocks()) + ")";
  if (values == nullptr) throw InvalidArgument(where + ": values pointer is null");
  if (ambient_size < 1) {
    throw InvalidArgument(where + ": ambient_size " + std::to_string(ambient_size) + " is not >= 1");
  }
  int tangent = ambient_size;
  if (manifold) {
    if (manifold->ambient_size() != ambient_size) {
      throw InvalidArgument(where + ": ambient_size " + std::to_string(ambient_size) +
                            " differs from the manifold's ambient size " +
                            std::to_string(manifold->ambient_size()));
    }
    tangent = manifold->tangent_size();
    if (tangent < 1) {
      throw InvalidArgument(where + ": the manifold's tangent size " + std::to_string(tangent) +
                            " is not >= 1");
    }
  }
  for (int i = 0; i < ambient_size; ++i) {
    if (!std::isfinite(values[i])) {
      throw InvalidArgument(where + ": value[" + std::to_string(i) + "] = " +
                            format_double(values[i]) + " is not finite");
    }
  }
  const int index = num_parameter_blocks();
  const auto [it, inserted] = index_of_pointer_.emplace(values, index);
  if (!inserted) {
    throw InvalidArgument(where + ": this values pointer was already added as parameter block " +
                          std::to_string(it->second));
  }
  ParameterInfo info;
  info.values = values;
  info.ambient_size = ambient_size;
  info.tangent_size = tangent;
  info.manifold = std::move(manifold);
  parameters_.push_back(std::move(info));
  return ParameterBlockId{index};
}

std::optional<ParameterBlockId> Problem::find_parameter_block(const double* values) const {
  const auto it = index_of_pointer_.find(values);
  if (it == index_of_pointer_.end()) return std::nullopt;
  return ParameterBlockId{it->second};
}

void Problem::set_parameter_block_constant(ParameterBlockId id) { parameter(id).constant = true; }
void Problem::set_parameter_block_variable(ParameterBlockId id) { parameter(id).constant = false; }
bool Problem::is_parameter_block_constant(ParameterBlockId id) const { return parameter(id).constant; }

const Eigen::MatrixXd& Problem::identity_sqrt_information() {
  static const Eigen::MatrixXd empty;
  return empty;
}

ResidualBlockId Problem::add_residual_block(std::shared_ptr<const ResidualFunction> function,
                                            std::vector<ParameterBlockId> blocks,
                                            Eigen::MatrixXd sqrt_information,
                                            std::shared_ptr<const LossFunction> loss, ResidualBlockName name) {
  if (!function) throw InvalidArgument(residual_block_context() + ": residual function is null");
  const int dim = function->residual_dim();
  if (dim < 1) {
    throw InvalidArgument(residual_block_context() + ": residual_dim() = " + std::to_string(dim) + " is not >= 1");
  }
  check_block_list(blocks);
  check_block_sizes(*function, blocks);
  check_sqrt_information(sqrt_information, dim);
  ResidualInfo info;
  info.function = std::move(function);
  info.weighting = share_weighting(sqrt_information, loss);
  store_name(info, std::move(name));
  info.dim = dim;
  info.first_block = static_cast<int>(block_ids_.size());
  info.num_blocks = static_cast<int>(blocks.size());
  block_ids_.insert(block_ids_.end(), blocks.begin(), blocks.end());
  for (const ParameterBlockId b : blocks) ++parameters_[static_cast<std::size_t>(b.index)].num_residuals;
  residuals_.push_back(std::move(info));
  num_residuals_ += dim;
  return ResidualBlockId{num_residual_blocks() - 1};
}

std::string Problem::residual_block_context() const {
  return "Problem::add_residual_block (would be residual block " + std::to_string(num_residual_blocks()) + ")";
}

void Problem::check_block_list(const std::vector<ParameterBlockId>& blocks) const {
  if (blocks.empty()) throw InvalidArgument(residual_block_context() + ": no parameter blocks given (need at least one)");
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const int b = blocks[i].index;
    if (b < 0 || b >= num_parameter_blocks()) {
      throw InvalidArgument(residual_block_context() + ": blocks[" + std::to_string(i) + "] = " + std::to_string(b) +
                            " is not a parameter block id (the problem has " +
                            std::to_string(num_parameter_blocks()) + " parameter blocks)");
    }
  }
  // Duplicates: for the usual few blocks by comparing every pair (no allocation), else sorted.
  const auto duplicated = [&](ParameterBlockId b) {
    return InvalidArgument(residual_block_context() + ": parameter block " + std::to_string(b.index) +
                           " appears more than once in the block list");
  };
  if (blocks.size() <= 32) {
    for (std::size_t i = 1; i < blocks.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (blocks[i] == blocks[j]) throw duplicated(blocks[i]);
      }
    }
  } else {
    std::vector<ParameterBlockId> sorted = blocks;
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end()) throw duplicated(*dup);
  }
}

void Problem::check_block_sizes(const ResidualFunction& function, const std::vector<ParameterBlockId>& blocks) const {
  const std::vector<ParameterBlockSize> expected = function.parameter_block_sizes();
  if (expected.empty()) return;
  if (expected.size() != blocks.size()) {
    throw InvalidArgument(residual_block_context() + ": the residual function expects " +
                          std::to_string(expected.size()) + " parameter blocks, got " + std::to_string(blocks.size()));
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const ParameterInfo& p = parameters_[static_cast<std::size_t>(blocks[i].index)];
    if (p.ambient_size != expected[i].ambient || p.tangent_size != expected[i].tangent) {
      throw InvalidArgument(residual_block_context() + ": block " + std::to_string(i) + " (parameter block " +
                            std::to_string(blocks[i].index) + ") has ambient/tangent size " +
                            std::to_string(p.ambient_size) + "/" + std::to_string(p.tangent_size) +
                            " but the residual function expects " + std::to_string(expected[i].ambient) + "/" +
                            std::to_string(expected[i].tangent));
    }
  }
}

void Problem::check_sqrt_information(const Eigen::MatrixXd& sqrt_information, int dim) const {
  if (sqrt_information.size() == 0) return;
  if (sqrt_information.rows() != sqrt_information.cols()) {
    throw InvalidArgument(residual_block_context() + ": sqrt_information is " + std::to_string(sqrt_information.rows()) +
                          "x" + std::to_string(sqrt_information.cols()) + ", expected square " + std::to_string(dim) +
                          "x" + std::to_string(dim));
  }
  if (sqrt_information.rows() != dim) {
    throw InvalidArgument(residual_block_context() + ": sqrt_information is " + std::to_string(sqrt_information.rows()) +
                          "x" + std::to_string(sqrt_information.cols()) + " but residual_dim() is " +
                          std::to_string(dim));
  }
  if (!all_finite(sqrt_information)) {
    throw InvalidArgument(residual_block_context() + ": sqrt_information has non-finite entries: " +
                          format_values(sqrt_information));
  }
}

int Problem::share_weighting(Eigen::MatrixXd& sqrt_information, std::shared_ptr<const LossFunction>& loss) {
  // Shared with one of the last few runs of blocks when equal (one copy per sensor, not per
  // reading; a quadrature rule's weights alternate, hence more than the last one).
  const std::shared_ptr<const Eigen::MatrixXd>* stored_sqrt_information = nullptr;
  for (std::size_t back = 1; back <= kWeightingLookBack && back <= weightings_.size(); ++back) {
    const std::size_t k = weightings_.size() - back;
    const Weighting& w = weightings_[k];
    const bool same_sqrt_information =
        sqrt_information.size() == 0
            ? w.sqrt_information == nullptr
            : w.sqrt_information != nullptr && w.sqrt_information->rows() == sqrt_information.rows() &&
                  w.sqrt_information->cols() == sqrt_information.cols() && *w.sqrt_information == sqrt_information;
    if (!same_sqrt_information) continue;
    if (w.loss == loss) return static_cast<int>(k);
    if (!stored_sqrt_information) stored_sqrt_information = &w.sqrt_information;
  }
  Weighting w;
  if (stored_sqrt_information) {
    w.sqrt_information = *stored_sqrt_information;
  } else if (sqrt_information.size() != 0) {
    w.sqrt_information = std::make_shared<const Eigen::MatrixXd>(std::move(sqrt_information));
  }
  w.loss = std::move(loss);
  weightings_.push_back(std::move(w));
  return static_cast<int>(weightings_.size()) - 1;
}

void Problem::store_name(ResidualInfo& info, ResidualBlockName name) {
  if (name.namer()) {
    if (info.name_source == kTextName) std::string().swap(names_[static_cast<std::size_t>(info.name_key)]);
    if (namers_.empty() || namers_.back() != name.namer()) namers_.push_back(name.namer());
    info.name_source = static_cast<int>(namers_.size()) - 1;
    info.name_key = name.key();
  } else if (!name.text().empty()) {
    if (info.name_source == kTextName) {
      names_[static_cast<std::size_t>(info.name_key)] = name.text();  // renamed: reuse its string
    } else {
      names_.push_back(name.text());
      info.name_source = kTextName;
      info.name_key = static_cast<std::int64_t>(names_.size()) - 1;
    }
  } else {
    if (info.name_source == kTextName) std::string().swap(names_[static_cast<std::size_t>(info.name_key)]);
    info.name_source = kNoName;
    info.name_key = 0;
  }
}

void Problem::set_residual_block_name(ResidualBlockId id, ResidualBlockName name) {
  residual(id);  // validates the id
  store_name(residuals_[static_cast<std::size_t>(id.index)], std::move(name));
}

std::string Problem::residual_block_name(ResidualBlockId id) const {
  const ResidualInfo& info = residual(id);
  if (info.name_source == kTextName) return names_[static_cast<std::size_t>(info.name_key)];
  if (info.name_source >= 0) return namers_[static_cast<std::size_t>(info.name_source)]->name(info.name_key);
  return {};
}

std::string Problem::describe_residual_block(ResidualBlockId id) const {
  const std::string name = residual_block_name(id);
  std::string s = "residual block " + std::to_string(id.index);
  if (!name.empty()) s += " ('" + name + "')";
  return s;
}

std::int64_t Problem::name_storage_bytes() const {
  std::int64_t bytes = detail::capacity_bytes(names_);
  for (const std::string& n : names_) {
    if (n.capacity() > std::string().capacity()) bytes += static_cast<std::int64_t>(n.capacity()) + 1;  // heap
  }
  return bytes;
}

std::int64_t Problem::storage_bytes() const {
  using detail::capacity_bytes;
  std::int64_t bytes = capacity_bytes(parameters_) + capacity_bytes(residuals_) + capacity_bytes(block_ids_) +
                       capacity_bytes(weightings_) + capacity_bytes(namers_) + capacity_bytes(callbacks_) +
                       name_storage_bytes();
  // The pointer index: a node per parameter block and the bucket array.
  bytes += static_cast<std::int64_t>(index_of_pointer_.size() * (sizeof(void*) + sizeof(std::pair<const double*, int>)) +
                                     index_of_pointer_.bucket_count() * sizeof(void*));
  const Eigen::MatrixXd* previous = nullptr;
  for (const Weighting& w : weightings_) {
    if (w.sqrt_information && w.sqrt_information.get() != previous) {
      bytes += static_cast<std::int64_t>(sizeof(Eigen::MatrixXd) + w.sqrt_information->size() * sizeof(double));
    }
    previous = w.sqrt_information.get();
  }
  return bytes;
}

void Problem::check_parameters_finite() const {
  for (std::size_t b = 0; b < parameters_.size(); ++b) {
    const ParameterInfo& p = parameters_[b];
    for (int i = 0; i < p.ambient_size; ++i) {
      if (!std::isfinite(p.values[i])) {
        throw InvalidArgument("Problem: parameter block " + std::to_string(b) + " value[" +
                              std::to_string(i) + "] = " + format_double(p.values[i]) +
                              " is not finite");
      }
    }
  }
}

void Problem::add_evaluation_callback(std::shared_ptr<EvaluationCallback> callback) {
  if (callback == nullptr) throw InvalidArgument("Problem::add_evaluation_callback: null callback");
  callbacks_.push_back(std::move(callback));
}

std::optional<double> Problem::evaluate_cost() const {
  prepare_for_evaluation(false);
  double cost = 0.0;
  std::vector<const double*> params;
  Eigen::VectorXd r;
  for (const ResidualInfo& res : residuals_) {
    params.clear();
    for (int k = 0; k < res.num_blocks; ++k) {
      params.push_back(parameters_[static_cast<std::size_t>(block_ids_[res.first_block + k].index)].values);
    }
    r.resize(res.dim);
    if (!res.function->evaluate(params.data(), r.data(), nullptr)) return std::nullopt;
    const Weighting& w = weightings_[static_cast<std::size_t>(res.weighting)];
    if (w.sqrt_information) r = *w.sqrt_information * r;
    const double s = r.squaredNorm();
    double rho[3] = {s, 1.0, 0.0};
    if (w.loss) w.loss->evaluate(s, rho);
    if (!std::isfinite(rho[0])) return std::nullopt;
    cost += 0.5 * rho[0];
  }
  return cost;
}

}  // namespace ctopt
