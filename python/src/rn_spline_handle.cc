// python/src/rn_spline_handle.cc — RnSplineHandle: an Rⁿ spline as R³ and R¹ splines on the same
// knots (rn_spline_handle.hpp).
#include "rn_spline_handle.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "spline_handle_impl.hpp"

namespace ctopt::python {

namespace {

/// One block of coordinates: the spline of coordinates [offset, offset + width) of the Rⁿ spline.
struct Block {
  int offset = 0;
  int width = 0;  // 3 or 1
  std::shared_ptr<SplineHandle> spline;
};

/// The widths of the blocks of Rⁿ: as many R³ as fit, then R¹ for the rest.
std::vector<int> block_widths(int n) {
  std::vector<int> widths(static_cast<std::size_t>(n / 3), 3);
  widths.insert(widths.end(), static_cast<std::size_t>(n % 3), 1);
  return widths;
}

/// The file of the block [offset, offset + width) of `file`'s vertices (a valid R<width> file when
/// `file` is a valid Rⁿ file).
SplineFile block_file(const SplineFile& file, int offset, int width) {
  SplineFile b;
  b.group = rn_group_name(width);
  b.order = file.order;
  b.knots = file.knots;
  b.control_vertices.reserve(file.control_vertices.size());
  for (const std::vector<double>& v : file.control_vertices)
    b.control_vertices.emplace_back(v.begin() + offset, v.begin() + offset + width);
  return b;
}

/// The handle of a block's file: the typed splines the module compiles.
std::shared_ptr<SplineHandle> make_block(const SplineFile& file) {
  return file.group == "R3" ? make_typed_spline<Rn<3>>(file) : make_typed_spline<Rn<1>>(file);
}

/// The SplineHandle of an Rⁿ spline (see rn_spline_handle.hpp).
class RnSplineHandle final : public SplineHandle {
 public:
  RnSplineHandle(int n, std::vector<Block> blocks) : name_(rn_group_name(n)), n_(n), blocks_(std::move(blocks)) {}

  std::string_view group() const override { return name_; }
  int order() const override { return blocks_.front().spline->order(); }
  const KnotSequence& knots() const override { return blocks_.front().spline->knots(); }
  int vertex_size() const override { return n_; }
  int num_control_vertices() const override { return blocks_.front().spline->num_control_vertices(); }

  void control_vertices(double* out) const override {
    const auto k = static_cast<std::size_t>(num_control_vertices());
    std::vector<double> part;
    for (const Block& b : blocks_) {
      part.resize(k * static_cast<std::size_t>(b.width));
      b.spline->control_vertices(part.data());
      scatter(part, b, k, out);
    }
  }

  int columns(Quantity quantity) const override {
    switch (quantity) {
      case Quantity::kOmegaBody:
      case Quantity::kOmegaInertial:
      case Quantity::kAlphaBody:
        throw InvalidArgument("what: '" + quantity_names()[static_cast<std::size_t>(quantity)] +
                              "' needs a unit-quaternion spline (group S3), but this spline has group " + name_);
      default:
        return n_;
    }
  }

  void evaluate(std::span<const double> times, std::span<const Quantity> what,
                std::span<double* const> out) const override {
    for (Quantity q : what) columns(q);  // the S3-only quantities throw before anything is written
    std::vector<std::vector<double>> parts(what.size());
    std::vector<double*> part_pointers(what.size());
    for (const Block& b : blocks_) {
      for (std::size_t q = 0; q < what.size(); ++q) {
        parts[q].resize(times.size() * static_cast<std::size_t>(b.width));
        part_pointers[q] = parts[q].data();
      }
      // Every block checks the times the same way: the first throws before anything is written.
      b.spline->evaluate(times, what, part_pointers);
      for (std::size_t q = 0; q < what.size(); ++q) scatter(parts[q], b, times.size(), out[q]);
    }
  }

  SplineFile to_file() const override {
    SplineFile file;
    file.group = name_;
    file.order = order();
    file.knots = knots().knots();
    const auto k = static_cast<std::size_t>(num_control_vertices());
    std::vector<double> rows(k * static_cast<std::size_t>(n_));
    control_vertices(rows.data());
    for (std::size_t j = 0; j < k; ++j)
      file.control_vertices.emplace_back(rows.begin() + static_cast<std::ptrdiff_t>(j) * n_,
                                         rows.begin() + static_cast<std::ptrdiff_t>(j + 1) * n_);
    return file;
  }

 private:
  /// Copies `rows` rows of a block's coordinates (row-major, b.width per row) into their columns
  /// of the row-major rows × n array `out`.
  void scatter(const std::vector<double>& part, const Block& b, std::size_t rows, double* out) const {
    const auto w = static_cast<std::size_t>(b.width);
    for (std::size_t i = 0; i < rows; ++i)
      std::copy_n(part.data() + i * w, w, out + i * static_cast<std::size_t>(n_) + static_cast<std::size_t>(b.offset));
  }

  std::string name_;
  int n_;
  std::vector<Block> blocks_;
};

void check_dimension(int n) {
  if (n < 1 || n > kMaxRnDimension)
    throw InvalidArgument(rn_group_name(n) + ": dimension " + std::to_string(n) + ", expected 1 ... " +
                          std::to_string(kMaxRnDimension));
}

}  // namespace

std::shared_ptr<SplineHandle> make_rn_spline(int n, const SplineFile& file) {
  check_dimension(n);
  validate_spline_file(file);
  if (file.group != rn_group_name(n))
    throw InvalidArgument("spline file: group \"" + file.group + "\", expected \"" + rn_group_name(n) + "\"");
  std::vector<Block> blocks;
  int offset = 0;
  for (int width : block_widths(n)) {
    blocks.push_back(Block{offset, width, make_block(block_file(file, offset, width))});
    offset += width;
  }
  return std::make_shared<RnSplineHandle>(n, std::move(blocks));
}

std::shared_ptr<SplineHandle> fit_rn_spline(int n, const KnotSequence& knots, std::span<const double> times,
                                            std::span<const double> samples, const FitOptions& options) {
  check_dimension(n);
  if (samples.size() != times.size() * static_cast<std::size_t>(n))
    throw InvalidArgument("fit_spline: " + std::to_string(times.size()) + " times but " +
                          std::to_string(samples.size()) + " sample coordinates, expected " + std::to_string(n) +
                          " per time");
  // Column k = sample k: the row-major samples are the column-major n × N matrix.
  const Eigen::Map<const Eigen::MatrixXd> y(samples.data(), n, static_cast<Eigen::Index>(times.size()));
  const Eigen::MatrixXd c = fit_additive_spline(knots, times, y, options);
  SplineFile file;
  file.group = rn_group_name(n);
  file.order = knots.order();
  file.knots = knots.knots();
  for (Eigen::Index j = 0; j < c.cols(); ++j) file.control_vertices.emplace_back(c.col(j).data(), c.col(j).data() + n);
  return make_rn_spline(n, file);
}

}  // namespace ctopt::python
