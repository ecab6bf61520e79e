/// \file
/// ctopt/experiments/spacecraft/merge.hpp — joining the results of the shards of one experiment
/// (ctopt attitude merge A.json B.json ... `--output` ALL.json).
///
/// An experiment's seeds are independent and deterministic, so N machines can each run a shard
/// (`--shard K/N`: the seeds first_seed + i with i ≡ K mod N) and write its results document
/// (ctopt/experiments/spacecraft/results.hpp). merge_results reads the documents back and writes exactly the
/// document one unsharded run writes:
///
///     std::vector<ResultsFile> files;
///     for (const std::string& path : paths) files.push_back({path, load_json_file(path)});
///     save_json_file("all.json", merge_results(files));
///
/// The files must be shards of the same experiment: equal "preset", "parameter" and "config" except
/// "config"."threads"; the same results entries ((value, estimator) pairs, in the same order, with the
/// same members); seeds that are pairwise disjoint and together the experiment's whole ensemble
/// first_seed … first_seed + seeds − 1. Shards of different counts may be mixed (0/2 with 1/4 and
/// 3/4), and a single unsharded file merges to itself.
///
/// The merged document: "preset", "parameter" and "config" of the first file (also its "threads":
/// the shards' thread counts are wall-clock settings that cannot be equal between runs);
/// "shard": null; "seed_numbers": every seed, ascending; per results entry every per-seed array
/// (made_deg, iterations, solve_seconds and any RunHooks::series) joined in seed order, and
/// "mean_deg", "std_deg" and "failed" recomputed from the per-seed MADE values (made_statistics, in
/// seed order, so they equal the unsharded run's bit for bit). "threads" and "solve_seconds" (the
/// shards' own wall times, kept per seed) are therefore the only members in which the merged file can
/// differ from one unsharded run of the experiment.
///
/// Errors: ctopt::InvalidArgument whose message starts with the file's name and says what was
/// expected — a document that is not a results file (a member missing or of the wrong kind, per-seed
/// arrays of the wrong length, seed numbers that do not match its shard), a file of another
/// experiment (naming the first differing member and the value in the first file), a seed that is
/// also in an earlier file, and (naming no file) seeds that no file holds. Malformed JSON is
/// load_json_file's ctopt::ParseError "<file>:<line>:<column>: ...".
#pragma once

#include <string>
#include <vector>

#include "ctopt/core/json.hpp"

namespace ctopt::spacecraft {

/// One results document and the name its messages use (usually the path).
struct ResultsFile {
  std::string name;    ///< name in error messages (usually the path)
  JsonValue document;  ///< the parsed results document
};

/// The document one unsharded run of the files' experiment writes (see header). Throws
/// ctopt::InvalidArgument naming the file and what was expected; for no files at all, too.
JsonValue merge_results(const std::vector<ResultsFile>& files);

}  // namespace ctopt::spacecraft
