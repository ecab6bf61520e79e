# Tests of ctopt::spline (one ctopt_add_test per test file).
