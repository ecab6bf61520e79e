# Both test files in one translation unit (ctopt_add_test_batch).
ctopt_add_test_batch(core_tests DEPS ctopt::core
  TEST core_test format_test.cc
  TEST core_json_test json_test.cc)
