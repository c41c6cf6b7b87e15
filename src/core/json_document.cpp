#include "stereoguide/core/json_document.hpp"

#include <set>
#include <vector>

#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide {

nlohmann::json parse_json_document(const std::string& text, const std::string& file) {
  check_document_bounds(text, file);
  // One set of keys per open object; a key path for the message.
  std::vector<std::set<std::string>> keys;
  std::vector<std::string> path;
  std::string repeated;
  const nlohmann::json::parser_callback_t callback =
      [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (event == Event::object_start) {
          keys.emplace_back();
          path.emplace_back();
        } else if (event == Event::object_end) {
          if (!keys.empty()) keys.pop_back();
          if (!path.empty()) path.pop_back();
        } else if (event == Event::key && !keys.empty()) {
          const std::string key = parsed.get<std::string>();
          path.back() = key;
          if (!keys.back().insert(key).second && repeated.empty()) {
            for (const std::string& part : path) repeated += (repeated.empty() ? "" : ".") + part;
          }
        }
        return true;
      };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, callback, true, false);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("not valid JSON: ") + e.what(), file);
  }
  if (!repeated.empty())
    throw Error("key given twice (the first would be ignored)", file + ":" + repeated);
  return j;
}

nlohmann::json read_json_document(const std::filesystem::path& path) {
  return parse_json_document(read_document_text(path), path.string());
}

}  // namespace stereoguide
