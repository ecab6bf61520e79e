# ctopt::solver — block-sparse Gauss–Newton / Levenberg–Marquardt (depends on core, lie).
set(CTOPT_SOLVER_SOURCES
  src/manifold.cc
  src/loss_function.cc
  src/robust_correction.cc
  src/problem.cc)
ctopt_add_module(NAME solver SOURCES ${CTOPT_SOLVER_SOURCES} DEPS ctopt::lie Threads::Threads)
if(CTOPT_WITH_CHOLMOD)
  target_link_libraries(ctopt_solver PUBLIC CHOLMOD::CHOLMOD)
  target_compile_definitions(ctopt_solver PRIVATE CTOPT_HAVE_CHOLMOD)
endif()
