// python/src/spline_handle.cc — the group dispatch of spline_handle.hpp; the groups' code is in
// spline_groups_*.cc (S3, SO3, SE3 and the blocks R3, R1) and rn_spline_handle.cc (R1 … R16).
#include "spline_handle.hpp"

#include <functional>

#include "rn_spline_handle.hpp"
#include "spline_handle_impl.hpp"

namespace ctopt::python {

namespace {

/// The entry points of one group.
struct GroupEntry {
  std::string name;
  std::function<std::shared_ptr<SplineHandle>(const SplineFile&)> make;
  std::function<std::shared_ptr<SplineHandle>(const KnotSequence&, std::span<const double>,
                                                    std::span<const double>, const FitOptions&)>
      fit;
};

const std::vector<GroupEntry>& group_entries() {
  static const std::vector<GroupEntry> entries = [] {
    std::vector<GroupEntry> e{
        GroupEntry{std::string(S3::kName), make_typed_spline<S3>, fit_typed_spline<S3>},
        GroupEntry{std::string(SO3::kName), make_typed_spline<SO3>, fit_typed_spline<SO3>},
        GroupEntry{std::string(SE3::kName), make_typed_spline<SE3>, fit_typed_spline<SE3>},
    };
    // R1 … R16: R3 and R1 splines on the same knots (rn_spline_handle.hpp).
    for (int n = 1; n <= kMaxRnDimension; ++n)
      e.push_back(GroupEntry{rn_group_name(n), [n](const SplineFile& file) { return make_rn_spline(n, file); },
                             [n](const KnotSequence& knots, std::span<const double> times,
                                 std::span<const double> samples, const FitOptions& options) {
                               return fit_rn_spline(n, knots, times, samples, options);
                             }});
    return e;
  }();
  return entries;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

const GroupEntry& find_group(std::string_view group) {
  for (const GroupEntry& e : group_entries())
    if (e.name == group) return e;
  throw InvalidArgument("group '" + std::string(group) + "' is not known, expected one of " + joined(spline_groups()));
}

}  // namespace

const std::vector<std::string>& quantity_names() {
  static const std::vector<std::string> names{"value",        "omega_body",   "omega_inertial", "alpha_body",
                                              "derivative_1", "derivative_2", "derivative_3"};
  return names;
}

Quantity parse_quantity(std::string_view name) {
  const std::vector<std::string>& names = quantity_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<Quantity>(i);
  throw InvalidArgument("what: unknown quantity '" + std::string(name) + "', expected one of " + joined(names));
}

const std::vector<std::string>& spline_groups() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const GroupEntry& e : group_entries()) n.push_back(e.name);
    return n;
  }();
  return names;
}

int group_vertex_size(std::string_view group) {
  find_group(group);
  return spline_file_vertex_size(group);
}

std::shared_ptr<SplineHandle> make_spline(const SplineFile& file, std::string_view where) {
  validate_spline_file(file, where);
  return find_group(file.group).make(file);
}

std::shared_ptr<SplineHandle> fit_spline(std::string_view group, const KnotSequence& knots,
                                               std::span<const double> times, std::span<const double> samples,
                                               const FitOptions& options) {
  return find_group(group).fit(knots, times, samples, options);
}

}  // namespace ctopt::python
