# sg_module(NAME DEPS ...): one library per module, built from src/NAME/*.cpp, public headers in
# include/stereoguide/NAME/. Tests in tests/NAME/*_test.cpp become the executable test_NAME.
# Sources are globbed (CONFIGURE_DEPENDS) so adding a file to a module needs no CMake edit.
function(sg_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(sg_${name} STATIC ${srcs})
    target_include_directories(sg_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(sg_${name} PUBLIC ${M_DEPS} PRIVATE sg_warnings)
  else()
    add_library(sg_${name} INTERFACE)
    target_include_directories(sg_${name} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(sg_${name} INTERFACE ${M_DEPS})
  endif()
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
