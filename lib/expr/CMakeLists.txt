ctopt_add_module(NAME expr DEPS ctopt::spline ctopt::solver Boost::headers)
