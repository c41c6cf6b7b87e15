#include <iostream>

#include "commands.hpp"
#include "stereoguide/core/atomic_file.hpp"

namespace stereoguide::cli {

void not_yet_available(const std::string& command, int issue) {
  throw NotYetAvailable{"`stereoguide " + command + "` is not yet available (tracked in issue " +
                        std::to_string(issue) + ")"};
}

void emit_json(const nlohmann::json& value, const std::string& json_path) {
  const std::string text = value.dump(2) + "\n";
  if (json_path.empty() || json_path == "-") {
    std::cout << text << std::flush;
  } else {
    write_text_atomically(json_path, text);
  }
}

}  // namespace stereoguide::cli
