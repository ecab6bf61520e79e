# ctopt::expr — expression templates producing solver residual blocks (depends on spline, solver).
ctopt_add_module(NAME expr SOURCES src/jacobian_checker.cc DEPS ctopt::spline ctopt::solver Boost::headers)
