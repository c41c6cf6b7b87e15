# Shared helpers for tests (test data paths, the simulator for ground truth, the CLI path).
file(GLOB support_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/support/*.cpp)
add_library(sg_test_support STATIC ${support_srcs})
target_include_directories(sg_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(sg_test_support PUBLIC sg_core GTest::gtest)
target_compile_definitions(sg_test_support PUBLIC
  SG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  SG_CLI_PATH="${PROJECT_BINARY_DIR}/bin/stereoguide")

get_property(modules GLOBAL PROPERTY SG_MODULES)
foreach(m IN LISTS modules)
  sg_module_tests(${m})
endforeach()
# CLI tests run the built binary (contract checks: names, exit codes, no partial output).
file(GLOB cli_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cli/*.cpp)
if(cli_tests)
  add_executable(test_cli ${cli_tests})
  target_link_libraries(test_cli PRIVATE sg_test_support GTest::gtest_main sg_warnings)
  add_dependencies(test_cli stereoguide)
  gtest_discover_tests(test_cli DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
# The demo report opened in headless Chromium (issue 8): a --quick demo run, then the page's own
# record of rendered charts, loaded images and console errors, and a screenshot.
add_test(NAME DemoReport.OpensInHeadlessChromium
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/report/browser_test.sh $<TARGET_FILE:stereoguide>
                 ${PROJECT_BINARY_DIR}/browser-test)
set_tests_properties(DemoReport.OpensInHeadlessChromium PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
# The installed package (examples/): installed into a temporary prefix, the examples built against
# it (not against this tree) and run. Needs the CLI to render its test pair. Not in sanitizer
# builds: the examples are built as a user builds them, uninstrumented, and an uninstrumented
# program cannot load instrumented libraries.
if(TARGET stereoguide AND NOT SG_SANITIZE)
  add_test(NAME Install.ExamplesBuildAgainstInstalledPackage
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/examples_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/install-test)
  set_tests_properties(Install.ExamplesBuildAgainstInstalledPackage PROPERTIES
    TIMEOUT 900 RUN_SERIAL TRUE
    ENVIRONMENT "CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
