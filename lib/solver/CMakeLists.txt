# ctopt::solver — block-sparse Gauss–Newton / Levenberg–Marquardt (depends on core, lie).
# With CTOPT_WITH_CHOLMOD (default) the CHOLMOD backend is compiled in (CTOPT_HAVE_CHOLMOD);
# without it only Eigen's SimplicialLDLT is available.
add_compile_options(${CTOPT_NUMERIC_COVERAGE_OPTIONS})  # fuzzer builds: no trace-cmp here (CMakeLists.txt)
set(CTOPT_SOLVER_SOURCES
  src/manifold.cc
  src/loss_function.cc
  src/robust_loss_kind.cc
  src/robust_correction.cc
  src/problem.cc
  src/residual_block_name.cc
  src/thread_pool.cc
  src/ordering.cc
  src/program.cc
  src/normal_equations.cc
  src/linear_solver.cc
  src/eigen_ldlt_solver.cc
  src/levenberg_marquardt_policy.cc
  src/termination.cc
  src/rank_check.cc
  src/iteration_log.cc
  src/minimizer.cc
  src/solver.cc
  src/summary.cc
  src/covariance.cc)
if(CTOPT_WITH_CHOLMOD)
  list(APPEND CTOPT_SOLVER_SOURCES src/cholmod_solver.cc)
endif()
ctopt_add_module(NAME solver SOURCES ${CTOPT_SOLVER_SOURCES} DEPS ctopt::lie Threads::Threads)
if(CTOPT_WITH_CHOLMOD)
  target_link_libraries(ctopt_solver PUBLIC CHOLMOD::CHOLMOD)
  target_compile_definitions(ctopt_solver PRIVATE CTOPT_HAVE_CHOLMOD)
endif()
