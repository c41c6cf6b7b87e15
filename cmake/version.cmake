# <stereoguide/version.hpp>: the project version as compile-time constants, generated from
# project(VERSION) so the header, the CMake package version and the SONAME never disagree.
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/include/stereoguide/version.hpp @ONLY)
