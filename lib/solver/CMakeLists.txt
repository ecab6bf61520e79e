ctopt_add_module(NAME solver DEPS ctopt::lie Threads::Threads)
