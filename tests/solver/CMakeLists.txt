# Tests of ctopt::solver (one ctopt_add_test per test file).
ctopt_add_test(solver_problem_test SOURCES problem_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_test SOURCES solver_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_rotation_averaging_test SOURCES rotation_averaging_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_robust_loss_test SOURCES robust_loss_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_determinism_test SOURCES determinism_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_covariance_test SOURCES covariance_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_allocation_test SOURCES allocation_test.cc DEPS ctopt::solver)
