ctopt_add_module(NAME spline DEPS ctopt::lie Boost::headers)
