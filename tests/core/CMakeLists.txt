ctopt_add_test(core_test SOURCES format_test.cc DEPS ctopt::core)
