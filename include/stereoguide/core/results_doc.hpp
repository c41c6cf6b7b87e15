#pragma once
// docs/results.md is written by the commands that measure (DESIGN.md "Tests and measurements"),
// never by hand. Each command owns one section between markers
//   <!-- BEGIN section --> ... <!-- END section -->
// and replaces only that section, so commands can run in any order.
#include <filesystem>
#include <string>

namespace stereoguide {

// Replaces (or appends) the named section of the markdown file atomically. `markdown` should
// include the command that reproduces it.
void update_results_section(const std::filesystem::path& results_md, const std::string& section,
                            const std::string& markdown);

}  // namespace stereoguide
