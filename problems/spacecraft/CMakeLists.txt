# The spacecraft attitude problems of the seed paper's Section IV, in two layers (each a static
# library depending only on the ones before it; both share include/ctopt/spacecraft/):
#   ctopt::spacecraft_sim  simulator: environment, dynamics, sensors (no estimator knowledge)
#   ctopt::spacecraft      the problem: metric, q-method, initialization, the gyro-based and the
#                          dynamics-based spline estimators, the splVan and MEKF baselines (every
#                          residual an expression); links ctopt::spacecraft_sim.
# The experiment harness of Section V (presets, sweeps, seeds in parallel, results, merge, dump, the
# approximation study) is a layer above, in experiments/spacecraft (ctopt::spacecraft_experiments).
ctopt_add_module(NAME spacecraft_sim
  SOURCES
    src/model.cc
    src/readings.cc
    src/environment.cc
    src/simulation.cc
  DEPS ctopt::lie ctopt::core)

ctopt_add_module(NAME spacecraft
  SOURCES
    src/trajectory.cc
    src/sampled_trajectory.cc
    src/metric.cc
    src/attitude_covariance.cc
    src/uncertainty.cc
    src/qmethod.cc
    src/initialization.cc
    src/initial_state_search.cc
    src/screening.cc
    src/readings_file.cc
    src/telemetry.cc
    src/model_file.cc
    src/estimator.cc
    src/vandersteen_estimator.cc
    src/mekf_model.cc
    src/mekf.cc
    src/spline_problem.cc
    src/spline_problem_o2_4.cc
    src/spline_problem_o5_7.cc
    src/spline_problem_o8_10.cc
    src/spline_problem_o11_13.cc
    src/spline_problem_o14_16.cc
  DEPS ctopt::spacecraft_sim ctopt::attitude ctopt::expr ctopt::solver ctopt::spline ctopt::lie ctopt::core)
set_source_files_properties(src/readings_file.cc src/model_file.cc PROPERTIES COMPILE_OPTIONS "${CTOPT_PARSER_COVERAGE_OPTIONS}")  # fuzz_readings_file, fuzz_cli_attitude
