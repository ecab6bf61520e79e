# ctopt::spacecraft_experiments — the experiments of the seed paper's Section V on the spacecraft
# problem (ctopt::spacecraft): sweeps and presets (every figure), seeds run in parallel by a
# deterministic worker queue, JSON/CSV results and their table, the merge of shards, the CSV dump of a
# run's readings, and the pure approximation study (Fig. 16). Behind `ctopt attitude`.
# Headers: <ctopt/experiments/spacecraft/...>; the code stays in namespace ctopt::spacecraft.
ctopt_add_module(NAME spacecraft_experiments
  SOURCES
    src/sweep.cc
    src/experiment.cc
    src/presets.cc
    src/results.cc
    src/merge.cc
    src/dump.cc
    src/approximation.cc
    src/approximation_fit.cc
  DEPS ctopt::spacecraft ctopt::spacecraft_sim Threads::Threads)
