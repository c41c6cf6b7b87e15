#include "stereoguide/core/results_doc.hpp"

#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/output_files.hpp"

namespace stereoguide {

void update_results_section(const std::filesystem::path& results_md, const std::string& section,
                            const std::string& markdown) {
  std::string text;
  std::error_code ec;
  // An existing document that cannot be read is an error, never a reason to start it afresh
  // (that would replace the user's file by one section).
  if (std::filesystem::is_regular_file(results_md, ec)) {
    text = read_document_text(results_md, {.max_bytes = std::size_t{64} << 20});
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
  write_file(results_md, text);
}

}  // namespace stereoguide
