# The command-line program `ctopt`: one file per subcommand, dispatched from main.cc.
# The subcommands live in a small internal library so that tests can call them directly
# (tests/app/); it is not installed.
# Options are parsed with CLI11 (Debian: libcli11-dev, header-only), through cli_support.hpp.
find_package(CLI11 CONFIG REQUIRED)
add_library(ctopt_app_commands STATIC demo_command.cc eval_command.cc attitude_command.cc attitude_merge_command.cc attitude_estimate_command.cc
  cli_support.cc attitude_subcommands.cc attitude_approximation_command.cc attitude_plot_command.cc
  imu_command.cc times_file.cc)
target_include_directories(ctopt_app_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ctopt_app_commands PUBLIC ctopt::ctopt ctopt::spacecraft_experiments ctopt::imu PRIVATE CLI11::CLI11)

add_executable(ctopt_cli main.cc)
set_target_properties(ctopt_cli PROPERTIES OUTPUT_NAME ctopt)
target_link_libraries(ctopt_cli PRIVATE ctopt_app_commands)
install(TARGETS ctopt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `ctopt attitude plot` runs scripts/plot_results.py (matplotlib): installed to share/ctopt, and found
# in the source tree when run from the build tree (app/attitude_plot_command.cc).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_results.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ctopt)
# The two paths are compiled in a generated file of their own (app/build_paths.hpp says why).
set(CTOPT_PLOT_SCRIPT_SOURCE "${PROJECT_SOURCE_DIR}/scripts/plot_results.py")
set(CTOPT_PLOT_SCRIPT_INSTALLED "${CMAKE_INSTALL_FULL_DATADIR}/ctopt/plot_results.py")
configure_file(build_paths.cc.in ${CMAKE_CURRENT_BINARY_DIR}/build_paths.cc @ONLY)
target_sources(ctopt_app_commands PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/build_paths.cc)
