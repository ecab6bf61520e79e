# Tests of ctopt::expr (one ctopt_add_test per test file).
