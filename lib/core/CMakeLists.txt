ctopt_add_module(NAME core SOURCES src/format.cc src/json.cc src/version.cc DEPS Eigen3::Eigen)
target_compile_definitions(ctopt_core PRIVATE CTOPT_VERSION_STRING="${PROJECT_VERSION}")
