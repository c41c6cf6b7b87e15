cmake_minimum_required(VERSION 3.25)
project(stereoguide VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SG_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
# Built on its own, everything is on; as a subproject (add_subdirectory) only the libraries and the
# CLI are, so a robot project needs neither GoogleTest nor Google Benchmark to use the tree.
option(SG_BUILD_TESTS "Build the GoogleTest suite and register it with CTest" ${PROJECT_IS_TOP_LEVEL})
option(SG_BUILD_BENCH "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(SG_BUILD_CLI "Build the stereoguide command-line tool (needs CLI11)" ON)
option(SG_BUILD_PYTHON "Build the Python module stereoguide (needs pybind11)" ${PROJECT_IS_TOP_LEVEL})
# Installed libraries are shared with a SONAME by default; -DBUILD_SHARED_LIBS=OFF gives static ones.
# A parent project's own BUILD_SHARED_LIBS decides when we are its subproject.
if(PROJECT_IS_TOP_LEVEL)
  option(BUILD_SHARED_LIBS "Build shared libraries (OFF: static)" ON)
endif()
# 0.x: every minor release may change the ABI, so the SONAME carries major.minor.
set(SG_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(SG_BUILD_TESTS AND NOT SG_BUILD_CLI)
  message(STATUS "stereoguide: SG_BUILD_CLI is OFF, so the command-line tests are not built")
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# The installed CLI finds the installed libraries wherever the prefix is (make install PREFIX=...).
if(PROJECT_IS_TOP_LEVEL AND NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)  # plain YAML rig forms: ROS camera_info, Kalibr camchain
find_package(Threads REQUIRED)
if(SG_BUILD_CLI)
  find_package(CLI11 REQUIRED)
endif()
if(SG_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

include(cmake/sanitizers.cmake)

add_library(sg_warnings INTERFACE)
target_compile_options(sg_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${SG_WERROR}>:-Werror>)
# GCC documents that sanitizers raise false -Wmaybe-uninitialized warnings (seen in libstdc++'s
# <regex> under -fsanitize=address); it must follow -Wall to stay off, and only sanitizer builds drop it.
if(SG_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sg_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

if(SG_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()
include(cmake/version.cmake)
include(cmake/modules.cmake)

# Modules, lowest layer first (DESIGN.md "Layers"); a module may use only those listed before it.
sg_module(core       DEPS opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
sg_module(camera     DEPS sg_core opencv_calib3d yaml-cpp)
sg_module(geometry   DEPS sg_camera)
sg_module(robot      DEPS sg_geometry)
sg_module(stream     DEPS sg_robot opencv_videoio)
sg_module(sim        DEPS sg_robot)
sg_module(calib      DEPS sg_geometry)
sg_module(features   DEPS sg_geometry)
sg_module(obstacles  DEPS sg_features)
sg_module(stairs     DEPS sg_features sg_obstacles)
sg_module(ball       DEPS sg_features sg_robot opencv_videoio opencv_video)
sg_module(navigation DEPS sg_stairs sg_robot)
sg_module(handeye    DEPS sg_features sg_robot)
sg_module(experiments DEPS sg_sim sg_calib sg_stairs sg_ball sg_navigation sg_handeye)
sg_module(report     DEPS sg_experiments)
# The report's plotting libraries (third_party/vega) travel inside the binary.
include(cmake/embed_text.cmake)
sg_embed_text(${PROJECT_BINARY_DIR}/generated/vega_assets.cpp NAMESPACE stereoguide::report::assets
              NAMES vega_min_js vega_lite_min_js vega_embed_min_js
              FILES ${PROJECT_SOURCE_DIR}/third_party/vega/vega.min.js
                    ${PROJECT_SOURCE_DIR}/third_party/vega/vega-lite.min.js
                    ${PROJECT_SOURCE_DIR}/third_party/vega/vega-embed.min.js)
target_sources(sg_report PRIVATE ${PROJECT_BINARY_DIR}/generated/vega_assets.cpp)

# stereoguide::stereoguide: every module at once.
add_library(sg_all INTERFACE)
get_property(sg_all_modules GLOBAL PROPERTY SG_MODULES)
foreach(m IN LISTS sg_all_modules)
  target_link_libraries(sg_all INTERFACE sg_${m})
endforeach()
set_target_properties(sg_all PROPERTIES EXPORT_NAME stereoguide)
add_library(stereoguide::stereoguide ALIAS sg_all)

if(SG_BUILD_CLI)
  add_subdirectory(apps/stereoguide)
endif()
if(SG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SG_BUILD_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(fuzz)
include(cmake/install.cmake)
