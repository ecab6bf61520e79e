# Tests of ctopt::expr (one ctopt_add_test per test file).
ctopt_add_test(expr_nodes_test SOURCES nodes_test.cc DEPS ctopt::expr)
ctopt_add_test(expr_residual_test SOURCES residual_test.cc DEPS ctopt::expr)
ctopt_add_test(expr_spline_test SOURCES spline_test.cc DEPS ctopt::expr)
