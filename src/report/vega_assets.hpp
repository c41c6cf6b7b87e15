#pragma once
// The vendored Vega libraries (third_party/vega), embedded at build time by cmake/embed_text.cmake.
#include <string_view>

namespace stereoguide::report::assets {
std::string_view vega_min_js();
std::string_view vega_lite_min_js();
std::string_view vega_embed_min_js();
}  // namespace stereoguide::report::assets
