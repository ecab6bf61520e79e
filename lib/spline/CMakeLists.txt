ctopt_add_module(NAME spline
  SOURCES
    src/knot_sequence.cc
    src/basis.cc
  DEPS ctopt::lie Boost::headers)
# Fitting, quaternion association and the spline file format (helper "fit").
target_sources(ctopt_spline PRIVATE src/association.cc src/spline_file.cc)
