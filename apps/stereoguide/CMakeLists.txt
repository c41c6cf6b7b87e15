file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(stereoguide ${cli_srcs})
target_link_libraries(stereoguide PRIVATE sg_report sg_stream CLI11::CLI11 sg_warnings)
target_compile_definitions(stereoguide PRIVATE SG_VERSION="${PROJECT_VERSION}")
# CLI11 and json are heavy header-only libraries included by every subcommand file.
target_precompile_headers(stereoguide PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <opencv2/core.hpp> <Eigen/Geometry>)
