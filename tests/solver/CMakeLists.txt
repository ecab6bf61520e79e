# Tests of ctopt::solver (one ctopt_add_test per test file).
ctopt_add_test(solver_problem_test SOURCES problem_test.cc DEPS ctopt::solver)
ctopt_add_test(solver_test SOURCES solver_test.cc DEPS ctopt::solver)
