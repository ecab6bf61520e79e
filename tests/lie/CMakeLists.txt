ctopt_add_test(lie_s3_test SOURCES s3_test.cc DEPS ctopt::lie)
