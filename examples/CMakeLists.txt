# The examples, built as an outside project would build them: against the INSTALLED package.
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/your/prefix && cmake --build build-examples
# (tests/install/examples_test.sh does exactly this in a temporary prefix.)
cmake_minimum_required(VERSION 3.25)
project(stereoguide_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(stereoguide 0.1 CONFIG REQUIRED)
message(STATUS "stereoguide ${stereoguide_VERSION} from ${stereoguide_DIR}")

# One module is enough for each program; stereoguide::stereoguide links them all.
add_executable(measure_stair measure_stair.cpp)
target_link_libraries(measure_stair PRIVATE stereoguide::stairs)
add_executable(track_ball track_ball.cpp)
target_link_libraries(track_ball PRIVATE stereoguide::ball)
add_executable(calibrate_rig calibrate_rig.cpp)
target_link_libraries(calibrate_rig PRIVATE stereoguide::calib)
add_executable(servo_my_arm servo_my_arm.cpp)
target_link_libraries(servo_my_arm PRIVATE stereoguide::handeye stereoguide::sim)
