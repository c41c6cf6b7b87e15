#include "stereoguide/core/results_doc.hpp"

#include <fstream>
#include <sstream>

#include "stereoguide/core/atomic_file.hpp"

namespace stereoguide {

void update_results_section(const std::filesystem::path& results_md, const std::string& section,
                            const std::string& markdown) {
  std::string text;
  if (std::ifstream in(results_md); in) {
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  } else {
    text =
        "# Results\n\nEvery section below is written by the command it names; rerun it to "
        "refresh.\n";
  }
  const std::string begin = "<!-- BEGIN " + section + " -->";
  const std::string end = "<!-- END " + section + " -->";
  std::string block = begin;
  block.append("\n").append(markdown);
  if (block.back() != '\n') block.push_back('\n');
  block.append(end);
  const auto b = text.find(begin);
  const auto e = b == std::string::npos ? std::string::npos : text.find(end, b);
  if (b != std::string::npos && e != std::string::npos) {
    text.replace(b, e + end.size() - b, block);
  } else {
    if (!text.empty() && text.back() != '\n') text.push_back('\n');
    text.append("\n").append(block).append("\n");
  }
  write_text_atomically(results_md, text);
}

}  // namespace stereoguide
