add_compile_options(${CTOPT_NUMERIC_COVERAGE_OPTIONS})  # fuzzer builds: no trace-cmp here (CMakeLists.txt)
ctopt_add_module(NAME spline
  SOURCES
    src/knot_sequence.cc
    src/basis.cc
    src/angular_velocity.cc
    src/lie_spline_s3_o2_5.cc
    src/lie_spline_s3_o6_9.cc
    src/lie_spline_s3_o10_13.cc
    src/lie_spline_s3_o14_16.cc
    src/lie_spline_so3_o2_9.cc
    src/lie_spline_so3_o10_16.cc
    src/lie_spline_se3_o2_9.cc
    src/lie_spline_se3_o10_16.cc
    src/lie_spline_r3_o2_9.cc
    src/lie_spline_r3_o10_16.cc
  DEPS ctopt::lie Boost::headers)
# Fitting, quaternion association and the spline file format (helper "fit").
target_sources(ctopt_spline PRIVATE src/association.cc src/spline_file.cc src/fit.cc)
set_source_files_properties(src/spline_file.cc PROPERTIES COMPILE_OPTIONS "${CTOPT_PARSER_COVERAGE_OPTIONS}")  # fuzz_spline_file
