# ctopt::spacecraft — the spacecraft attitude problems of the seed paper's Section IV, in three
# layers (each a static library depending only on the ones before it; all share include/):
#   ctopt::spacecraft_sim         simulator: environment, dynamics, sensors (no estimator knowledge)
#   ctopt::spacecraft_estimators  metric, q-method, initialization, the gyro-based and the
#                                 dynamics-based spline estimators, the splVan and MEKF baselines
#                                 (every residual an expression)
#   ctopt::spacecraft             the experiment runner behind `ctopt attitude` (presets, seeds in
#                                 parallel, JSON/CSV results); link this one for everything.
ctopt_add_module(NAME spacecraft_sim
  SOURCES
    src/model.cc
    src/readings.cc
    src/environment.cc
    src/simulation.cc
  DEPS ctopt::lie ctopt::core)

ctopt_add_module(NAME spacecraft_estimators
  SOURCES
    src/trajectory.cc
    src/sampled_trajectory.cc
    src/metric.cc
    src/qmethod.cc
    src/initialization.cc
    src/screening.cc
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
  DEPS ctopt::spacecraft_sim ctopt::expr ctopt::solver ctopt::spline ctopt::lie ctopt::core)

ctopt_add_module(NAME spacecraft
  SOURCES
    src/sweep.cc
    src/experiment.cc
    src/presets.cc
    src/results.cc
    src/merge.cc
    src/dump.cc
    src/approximation.cc
    src/approximation_fit.cc
  DEPS ctopt::spacecraft_estimators ctopt::spacecraft_sim Threads::Threads)
