// Joining the results of shards (ctopt/experiments/spacecraft/merge.hpp).
#include "ctopt/experiments/spacecraft/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"

namespace ctopt::spacecraft {

namespace {

constexpr const char* kLayout = "expected the layout of ctopt attitude --json (ctopt/experiments/spacecraft/results.hpp)";

[[noreturn]] void not_results(const ResultsFile& file, const std::string& what) {
  throw InvalidArgument(file.name + ": not a ctopt attitude results file: " + what + ", " + kLayout);
}

std::string compact(const JsonValue& v) { return write_json(v, -1); }

/// The member `key` of `object` (which is called `where` in messages).
const JsonValue& member(const ResultsFile& file, const JsonValue& object, std::string_view key,
                        const std::string& where) {
  if (!object.is_object()) not_results(file, where + " is " + json_type_name(object.type()) + ", not an object");
  const JsonValue* v = object.find(key);
  if (!v) not_results(file, where + " has no member '" + std::string(key) + "'");
  return *v;
}

const JsonValue::Array& array(const ResultsFile& file, const JsonValue& v, const std::string& where) {
  if (!v.is_array()) not_results(file, where + " is " + json_type_name(v.type()) + ", not an array");
  return v.as_array();
}

/// An integer in [min, max] (a JSON number without a fraction).
std::int64_t integer(const ResultsFile& file, const JsonValue& v, const std::string& where, std::int64_t min,
                     std::int64_t max) {
  if (!v.is_number() || std::floor(v.as_number()) != v.as_number() || v.as_number() < static_cast<double>(min) ||
      v.as_number() > static_cast<double>(max))
    not_results(file, where + " is " + compact(v) + ", not an integer in [" + std::to_string(min) + ", " +
                          std::to_string(max) + "]");
  return static_cast<std::int64_t>(v.as_number());
}

/// What one file holds, checked against the results layout.
struct ShardFile {
  const ResultsFile* file = nullptr;
  std::uint64_t first_seed = 0;
  int seeds = 0;
  std::vector<std::uint64_t> seed_numbers;
  const JsonValue::Array* results = nullptr;
};

ShardFile read_shard(const ResultsFile& file) {
  const JsonValue& doc = file.document;
  if (!doc.is_object())
    not_results(file, std::string("the document is ") + json_type_name(doc.type()) + ", not an object");
  for (const char* key : {"preset", "parameter", "config", "shard", "seed_numbers", "results"})
    (void)member(file, doc, key, "the document");
  ShardFile s;
  s.file = &file;
  const JsonValue& config = member(file, doc, "config", "the document");
  s.seeds = static_cast<int>(
      integer(file, member(file, config, "seeds", "\"config\""), "\"config\".\"seeds\"", 1, 2147483647));
  s.first_seed =
      static_cast<std::uint64_t>(integer(file, member(file, config, "first_seed", "\"config\""),
                                         "\"config\".\"first_seed\"", 0, static_cast<std::int64_t>(kMaxSeed)));
  (void)member(file, config, "threads", "\"config\"");

  // The seeds: those of the shard (all without one), ascending.
  std::int64_t index = 0, count = 1;
  const JsonValue& shard = *doc.find("shard");
  if (!shard.is_null()) {
    count = integer(file, member(file, shard, "count", "\"shard\""), "\"shard\".\"count\"", 1, s.seeds);
    index = integer(file, member(file, shard, "index", "\"shard\""), "\"shard\".\"index\"", 0, count - 1);
  }
  std::vector<std::uint64_t> expected;
  for (std::int64_t i = index; i < s.seeds; i += count)
    expected.push_back(s.first_seed + static_cast<std::uint64_t>(i));
  const JsonValue::Array& numbers = array(file, *doc.find("seed_numbers"), "\"seed_numbers\"");
  for (std::size_t i = 0; i < numbers.size(); ++i)
    s.seed_numbers.push_back(static_cast<std::uint64_t>(integer(
        file, numbers[i], "\"seed_numbers\"[" + std::to_string(i) + "]", 0, static_cast<std::int64_t>(kMaxSeed))));
  if (s.seed_numbers != expected) {
    const std::string which = shard.is_null() ? std::string("an unsharded run")
                                              : "shard " + std::to_string(index) + "/" + std::to_string(count);
    not_results(file, "\"seed_numbers\" " + compact(*doc.find("seed_numbers")) + " are not the seeds of " + which +
                          " of " + std::to_string(s.seeds) + " seeds from " + std::to_string(s.first_seed));
  }

  // Every results entry: value, estimator, per-seed arrays of the right length.
  s.results = &array(file, *doc.find("results"), "\"results\"");
  const std::size_t n = s.seed_numbers.size();
  for (std::size_t e = 0; e < s.results->size(); ++e) {
    const std::string where = "\"results\"[" + std::to_string(e) + "]";
    const JsonValue& entry = (*s.results)[e];
    for (const char* key : {"value", "estimator", "made_deg", "mean_deg", "std_deg", "failed"})
      (void)member(file, entry, key, where);
    if (!entry.find("estimator")->is_string()) not_results(file, where + ".\"estimator\" is not a string");
    for (const auto& [key, v] : entry.as_object()) {
      if (key == "value" || key == "estimator" || key == "mean_deg" || key == "std_deg" || key == "failed") continue;
      const JsonValue::Array& per_seed = array(file, v, where + ".\"" + key + "\"");
      if (per_seed.size() != n)
        not_results(file, where + ".\"" + key + "\" has " + std::to_string(per_seed.size()) +
                              " values, expected one per seed (" + std::to_string(n) + ")");
    }
    for (const JsonValue& m : entry.find("made_deg")->as_array())
      if (!m.is_null() && !m.is_number())
        not_results(file, where + ".\"made_deg\" holds " + compact(m) + ", expected numbers and null");
  }
  return s;
}

/// The keys of an object, in order.
std::vector<std::string> keys(const JsonValue& object) {
  std::vector<std::string> out;
  for (const auto& [k, v] : object.as_object()) out.push_back(k);
  return out;
}

std::string key_list(const std::vector<std::string>& k) {
  std::string out;
  for (const std::string& x : k) out += (out.empty() ? "" : ", ") + x;
  return out;
}

/// Throws unless `b` is a shard of the experiment of `a` (see header).
void check_same_experiment(const ShardFile& a, const ShardFile& b) {
  const ResultsFile& fa = *a.file;
  const ResultsFile& fb = *b.file;
  const auto differ = [&](const std::string& what, const JsonValue& va, const JsonValue& vb) {
    throw InvalidArgument(fb.name + ": not a shard of the experiment of " + fa.name + ": " + what + " is " +
                          compact(vb) + ", expected " + compact(va) + " as in " + fa.name);
  };
  for (const char* key : {"preset", "parameter"})
    if (!(*fa.document.find(key) == *fb.document.find(key)))
      differ("\"" + std::string(key) + "\"", *fa.document.find(key), *fb.document.find(key));
  const JsonValue& ca = *fa.document.find("config");
  const JsonValue& cb = *fb.document.find("config");
  if (keys(ca) != keys(cb))
    throw InvalidArgument(fb.name + ": not a shard of the experiment of " + fa.name + ": \"config\" has the members " +
                          key_list(keys(cb)) + ", expected " + key_list(keys(ca)) + " as in " + fa.name);
  for (std::size_t i = 0; i < ca.as_object().size(); ++i) {
    const auto& [key, va] = ca.as_object()[i];
    if (key == "threads") continue;  // a wall-clock setting, not part of the experiment
    const JsonValue& vb = cb.as_object()[i].second;
    if (!(va == vb)) differ("\"config\".\"" + key + "\"", va, vb);
  }
  if (a.results->size() != b.results->size())
    throw InvalidArgument(fb.name + ": not a shard of the experiment of " + fa.name + ": " +
                          std::to_string(b.results->size()) + " results entries, expected " +
                          std::to_string(a.results->size()) + " as in " + fa.name);
  for (std::size_t e = 0; e < a.results->size(); ++e) {
    const JsonValue& ea = (*a.results)[e];
    const JsonValue& eb = (*b.results)[e];
    const std::string where = "\"results\"[" + std::to_string(e) + "]";
    for (const char* key : {"value", "estimator"})
      if (!(*ea.find(key) == *eb.find(key))) differ(where + ".\"" + key + "\"", *ea.find(key), *eb.find(key));
    if (keys(ea) != keys(eb))
      throw InvalidArgument(fb.name + ": not a shard of the experiment of " + fa.name + ": " + where +
                            " has the members " + key_list(keys(eb)) + ", expected " + key_list(keys(ea)) + " as in " +
                            fa.name);
  }
}

/// Where a seed's values are: file and position in its per-seed arrays.
struct SeedPlace {
  std::uint64_t seed;
  std::size_t file;
  std::size_t position;
};

JsonValue optional_number(const std::optional<double>& x) { return x ? JsonValue(*x) : JsonValue(); }

}  // namespace

JsonValue merge_results(const std::vector<ResultsFile>& files) {
  if (files.empty()) throw InvalidArgument("merge: no results files given, expected at least one");
  std::vector<ShardFile> shards;
  for (const ResultsFile& f : files) shards.push_back(read_shard(f));
  for (std::size_t i = 1; i < shards.size(); ++i) check_same_experiment(shards[0], shards[i]);

  // Disjoint seeds that together are the whole ensemble.
  std::vector<SeedPlace> places;
  for (std::size_t f = 0; f < shards.size(); ++f)
    for (std::size_t j = 0; j < shards[f].seed_numbers.size(); ++j) places.push_back({shards[f].seed_numbers[j], f, j});
  std::stable_sort(places.begin(), places.end(),
                   [](const SeedPlace& a, const SeedPlace& b) { return a.seed < b.seed; });
  for (std::size_t i = 1; i < places.size(); ++i)
    if (places[i].seed == places[i - 1].seed) {
      const std::size_t earlier = std::min(places[i].file, places[i - 1].file);
      const std::size_t later = std::max(places[i].file, places[i - 1].file);
      throw InvalidArgument(files[later].name + ": seed " + std::to_string(places[i].seed) + " is also in " +
                            files[earlier].name + ", expected shards with disjoint seeds");
    }
  const ShardFile& first = shards[0];
  std::vector<std::uint64_t> missing;
  std::size_t next = 0;
  for (int i = 0; i < first.seeds; ++i) {
    const std::uint64_t seed = first.first_seed + static_cast<std::uint64_t>(i);
    if (next < places.size() && places[next].seed == seed)
      ++next;
    else
      missing.push_back(seed);
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
    if (missing.size() > 10) list += ", ...";
    throw InvalidArgument("merge: the " + std::to_string(files.size()) +
                          (files.size() == 1 ? " file holds " : " files hold ") + std::to_string(places.size()) +
                          " of the " + std::to_string(first.seeds) + " seeds " + std::to_string(first.first_seed) +
                          " ... " + std::to_string(first.first_seed + static_cast<std::uint64_t>(first.seeds - 1)) +
                          " of the experiment; missing " + std::to_string(missing.size()) +
                          (missing.size() == 1 ? " seed: " : " seeds: ") + list +
                          ", expected every shard of the experiment");
  }

  // The merged entries: per-seed arrays in seed order, the statistics recomputed.
  JsonValue::Array results;
  for (std::size_t e = 0; e < first.results->size(); ++e) {
    const JsonValue& model = (*first.results)[e];
    const auto per_seed = [&](const std::string& key) {
      JsonValue::Array joined;
      for (const SeedPlace& p : places)
        joined.push_back((*shards[p.file].results)[e].find(key)->as_array()[p.position]);
      return joined;
    };
    const JsonValue::Array made = per_seed("made_deg");
    std::vector<std::optional<double>> values;
    JsonValue::Array failed;
    for (std::size_t i = 0; i < made.size(); ++i) {
      values.push_back(made[i].is_null() ? std::nullopt : std::optional<double>(made[i].as_number()));
      if (made[i].is_null()) failed.emplace_back(static_cast<double>(places[i].seed));
    }
    const MadeStatistics stats = made_statistics(values);
    JsonValue::Object entry;
    for (const auto& [key, v] : model.as_object()) {
      if (key == "value" || key == "estimator")
        entry.emplace_back(key, v);
      else if (key == "mean_deg")
        entry.emplace_back(key, optional_number(stats.mean));
      else if (key == "std_deg")
        entry.emplace_back(key, optional_number(stats.std_dev));
      else if (key == "failed")
        entry.emplace_back(key, JsonValue(failed));
      else
        entry.emplace_back(key, JsonValue(per_seed(key)));
    }
    results.emplace_back(std::move(entry));
  }

  JsonValue::Array seeds;
  for (const SeedPlace& p : places) seeds.emplace_back(static_cast<double>(p.seed));
  JsonValue::Object merged;
  for (const auto& [key, v] : first.file->document.as_object()) {
    if (key == "shard")
      merged.emplace_back(key, JsonValue());
    else if (key == "seed_numbers")
      merged.emplace_back(key, JsonValue(seeds));
    else if (key == "results")
      merged.emplace_back(key, JsonValue(results));
    else
      merged.emplace_back(key, v);
  }
  return JsonValue(std::move(merged));
}

}  // namespace ctopt::spacecraft
