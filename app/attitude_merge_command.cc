// `ctopt attitude merge FILE... --output FILE`: joins the --json results of the shards of one
// experiment (ctopt attitude --shard K/N) into the document one unsharded run writes
// (ctopt/experiments/spacecraft/merge.hpp). This file only parses flags, reads, calls the module and writes.
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "command.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/experiments/spacecraft/merge.hpp"

namespace ctopt::app {

namespace {

constexpr const char* kDescription =
    R"(Joins the results of the shards of one experiment, each written by
  ctopt attitude ... --shard K/N --json FILE
into exactly the JSON document one run of all seeds writes: the per-seed values in seed order,
mean, standard deviation and failed seeds recomputed from the per-seed MADE, "shard": null and
every seed in "seed_numbers". The files must be shards of the same experiment (equal preset,
sweep and configuration, except "threads"), with disjoint seeds that together are all seeds of
the experiment. The merged "threads" is the first file's; "solve_seconds" keeps every shard's
own wall times per seed: these two are the only members that can differ from one unsharded run.

example (GNU parallel, 8 shards):
  parallel ctopt attitude --preset fig5 --shard {}/8 --json fig5-{}.json ::: 0 1 2 3 4 5 6 7
  ctopt attitude merge fig5-?.json --output fig5.json
)";

constexpr const char* kFooter =
    R"(exit status: 0 on success; 1 if a file cannot be read, is not valid JSON or not a results
file, belongs to another experiment, repeats a seed of another file, or seeds are missing, or if
the output cannot be written (every message names the file and what was expected); 2 for a
usage error (no FILE, no --output, an unknown option).
)";

struct MergeOptions {
  std::vector<std::string> files;
  std::string output;
};

void define_options(CLI::App& app, MergeOptions& o) {
  configure_command(app, "ctopt attitude merge FILE... --output FILE", 24);
  app.description(kDescription);
  app.footer(kFooter);
  app.add_option("FILE", o.files, "the results files of the shards (ctopt attitude --json)")->option_text("...");
  app.add_option("--output,-o", o.output, "write the merged results to FILE")
      ->option_text("FILE")
      ->check(text_check([](const std::string& text) {
        return text.empty() ? std::string("option --output needs a non-empty value") : std::string();
      }));
  app.set_help_flag("-h,--help", "this text");
}

}  // namespace

int run_attitude_merge(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app;
  MergeOptions options;
  define_options(app, options);
  if (asks_for_help(args)) {
    out << app.help();
    return 0;
  }
  try {
    parse_arguments(app, args, "attitude merge");
    if (options.files.empty()) throw UsageError("no FILE given, expected the results files of the shards to merge");
    if (app.count("--output") == 0)
      throw UsageError("no --output given, expected --output FILE for the merged results");
  } catch (const UsageError& e) {
    err << "ctopt attitude merge: " << e.what() << "\n";
    return 2;
  }
  try {
    check_writable_file("--output", options.output);
    std::vector<spacecraft::ResultsFile> files;
    for (const std::string& path : options.files) files.push_back({path, load_json_file(path)});
    save_json_file(options.output, spacecraft::merge_results(files));
    return 0;
  } catch (const std::exception& e) {
    err << "ctopt attitude merge: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ctopt::app
