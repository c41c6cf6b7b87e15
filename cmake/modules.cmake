# sg_module(NAME DEPS ...): one library per module, built from src/NAME/*.cpp, public headers in
# include/stereoguide/NAME/. Tests in tests/NAME/*_test.cpp become the executable test_NAME.
# Sources are globbed (CONFIGURE_DEPENDS) so adding a file to a module needs no CMake edit.
#
# Each module is the target sg_NAME in this tree, stereoguide::NAME to the outside (an ALIAS here for
# add_subdirectory users, the exported name for find_package users), and the library file
# libstereoguide_NAME (shared with a SONAME unless BUILD_SHARED_LIBS is OFF).
# The headers in include/ are the public ones (installed); those in src/ are internal (never installed).
function(sg_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(public_includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(srcs)
    add_library(sg_${name} ${srcs})
    target_include_directories(sg_${name} PUBLIC ${public_includes} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    # Warnings are this tree's build policy, not a usage requirement: kept out of the export.
    target_link_libraries(sg_${name} PUBLIC ${M_DEPS} PRIVATE $<BUILD_INTERFACE:sg_warnings>)
    set_target_properties(sg_${name} PROPERTIES OUTPUT_NAME stereoguide_${name}
                          VERSION ${PROJECT_VERSION} SOVERSION ${SG_SOVERSION})
  else()
    add_library(sg_${name} INTERFACE)
    target_include_directories(sg_${name} INTERFACE ${public_includes})
    target_link_libraries(sg_${name} INTERFACE ${M_DEPS})
  endif()
  set_target_properties(sg_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(stereoguide::${name} ALIAS sg_${name})
  set_property(GLOBAL APPEND PROPERTY SG_MODULES ${name})
endfunction()

# Test executables are made after all modules exist (tests/CMakeLists.txt).
function(sg_module_tests name)
  file(GLOB tsrcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*.cpp)
  if(tsrcs)
    add_executable(test_${name} ${tsrcs})
    target_link_libraries(test_${name} PRIVATE sg_${name} sg_sim sg_test_support GTest::gtest_main GTest::gmock sg_warnings)
    target_precompile_headers(test_${name} PRIVATE <gtest/gtest.h> <opencv2/core.hpp> <Eigen/Geometry>)
    gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES ENVIRONMENT "SG_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data")
  endif()
endfunction()
