# Tests of ctopt::solver (one ctopt_add_test per test file).
