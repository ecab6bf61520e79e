/// \file
/// ctopt/spacecraft/initial_state_search_options.hpp — the tuning of the initial-state search of
/// the batch estimators (ctopt/spacecraft/initial_state_search.hpp), a member of EstimatorSettings.
#pragma once

namespace ctopt::spacecraft {

/// The tuning of search_initial_state (ctopt/spacecraft/initial_state_search.hpp; the defaults are
/// the measured design of docs/SPACECRAFT.md, "Initialization").
struct InitialStateSearchOptions {
  int attitude_starts = 8;           ///< N_ψ ≥ 1, rotations about the first bearing direction
  double first_window = 30.0;        ///< w₁ before the floor of 8 sensor periods, s, > 0
  double rate_prior_sigmas = 3.0;    ///< the rate grid spans ± this many σ_r, ≥ 0
  int iterations_per_window = 15;    ///< LM iterations per start on every window but the last, ≥ 1
  int final_iterations = 50;         ///< LM iterations per start on the last window, ≥ 1
  double prune_threshold = 25.0;     ///< drop starts whose J exceeds the best's by more, ≥ 0
  bool anchors = true;               ///< the cell anchors of the windows shorter than T
};

}  // namespace ctopt::spacecraft
