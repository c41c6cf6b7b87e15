# libFuzzer targets (fuzz/README.md): every reader of outside input. Built only with
# -DSG_BUILD_FUZZERS=ON and clang (`make fuzz-build`), which also sets SG_SANITIZE to
# fuzzer-no-link,address,undefined so the library is instrumented for coverage and memory errors.
option(SG_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
if(NOT SG_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SG_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

add_library(sg_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(sg_fuzz_support PUBLIC sg_core sg_camera sg_sim)
target_include_directories(sg_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(sg_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE sg_fuzz_support ${F_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND SG_FUZZERS ${name})
  set(SG_FUZZERS ${SG_FUZZERS} PARENT_SCOPE)
endfunction()

sg_fuzzer(fuzz_rig_reader SOURCES fuzz_rig_reader.cpp DEPS sg_camera)
sg_fuzzer(fuzz_plain_yaml_rig SOURCES fuzz_plain_yaml_rig.cpp DEPS sg_camera)
sg_fuzzer(fuzz_scene_reader SOURCES fuzz_scene_reader.cpp DEPS sg_sim)
sg_fuzzer(fuzz_moves_reader SOURCES fuzz_moves_reader.cpp DEPS sg_calib)
sg_fuzzer(fuzz_stairs_image SOURCES fuzz_stairs_image.cpp DEPS sg_stairs)
sg_fuzzer(fuzz_ball_frames SOURCES fuzz_ball_frames.cpp DEPS sg_ball)
# The command line: every command's options and checks, the commands themselves not run.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/stereoguide/*.cpp)
list(FILTER cli_srcs EXCLUDE REGEX "/main\\.cpp$")
sg_fuzzer(fuzz_cli_args SOURCES fuzz_cli_args.cpp ${cli_srcs} DEPS sg_report sg_stream CLI11::CLI11)
target_include_directories(fuzz_cli_args PRIVATE ${PROJECT_SOURCE_DIR}/apps/stereoguide)
target_compile_definitions(fuzz_cli_args PRIVATE SG_VERSION="${PROJECT_VERSION}")

add_custom_target(sg_fuzzers DEPENDS ${SG_FUZZERS})
