# The command-line program `ctopt`: one file per subcommand, dispatched from main.cc.
add_executable(ctopt_cli main.cc demo_command.cc)
set_target_properties(ctopt_cli PROPERTIES OUTPUT_NAME ctopt)
target_link_libraries(ctopt_cli PRIVATE ctopt::ctopt)
install(TARGETS ctopt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
