ctopt_add_test(core_test SOURCES format_test.cc DEPS ctopt::core)
ctopt_add_test(core_json_test SOURCES json_test.cc DEPS ctopt::core)
