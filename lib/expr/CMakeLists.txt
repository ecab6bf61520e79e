# ctopt::expr — expression templates producing solver residual blocks (depends on spline, solver).
add_compile_options(${CTOPT_NUMERIC_COVERAGE_OPTIONS})  # fuzzer builds: no trace-cmp here (CMakeLists.txt)
ctopt_add_module(NAME expr SOURCES src/jacobian_checker.cc DEPS ctopt::spline ctopt::solver Boost::headers)
