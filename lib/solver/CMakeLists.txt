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
  # CHOLMOD is linked by everything that links ctopt_solver (the static library's link interface,
  # $<LINK_ONLY:>: the library without its include folder), but its define and its headers are given
  # only to the sources that use them. No public header includes cholmod.h, so a consumer's compile
  # line does not name CHOLMOD's folder, and the other solver objects have the same command line in
  # the CHOLMOD and in the Eigen-only build (ccache reuses them in the test command's consumer check;
  # docs/BUILDING.md).
  set_property(TARGET ctopt_solver APPEND PROPERTY INTERFACE_LINK_LIBRARIES $<LINK_ONLY:CHOLMOD::CHOLMOD>)
  set_source_files_properties(src/linear_solver.cc src/cholmod_solver.cc TARGET_DIRECTORY ctopt_solver
                              PROPERTIES COMPILE_DEFINITIONS CTOPT_HAVE_CHOLMOD)
  get_target_property(_ctopt_cholmod_include CHOLMOD::CHOLMOD INTERFACE_INCLUDE_DIRECTORIES)
  set_source_files_properties(src/cholmod_solver.cc TARGET_DIRECTORY ctopt_solver
                              PROPERTIES COMPILE_OPTIONS "-isystem;${_ctopt_cholmod_include}")
endif()
