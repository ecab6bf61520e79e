# A project of someone else's that uses an installed ctopt, exactly as the README tells users to:
#   find_package(ctopt CONFIG REQUIRED) + target_link_libraries(<target> PRIVATE ctopt::ctopt).
# Eigen, Boost (Hana) and, when ctopt was built with it, CHOLMOD must be found transitively by
# ctopt's package config; this file names none of them. scripts/consumer-check.sh configures it
# against a temporary install prefix (CMAKE_PREFIX_PATH) for the CHOLMOD and the Eigen-only build.
cmake_minimum_required(VERSION 3.20)
project(ctopt_consumer LANGUAGES CXX)

find_package(ctopt 0.1 CONFIG REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE ctopt::ctopt)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
# The value the package reports, so the program can check that it runs the backend it was built for.
if(ctopt_WITH_CHOLMOD)
  target_compile_definitions(consumer PRIVATE CONSUMER_EXPECTS_CHOLMOD=1)
else()
  target_compile_definitions(consumer PRIVATE CONSUMER_EXPECTS_CHOLMOD=0)
endif()
message(STATUS "ctopt ${ctopt_VERSION} from ${ctopt_DIR}, CHOLMOD backend: ${ctopt_WITH_CHOLMOD}")
