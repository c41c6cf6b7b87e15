#pragma once
// A JSON file a user wrote (a moves list), read without trusting it: the bounds of
// core/document_reader.hpp first (size, nesting depth), then parsed with a key given twice in any
// object refused (nlohmann::json keeps the last one silently, so a corrected value written above a
// stale one would be lost).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace stereoguide {

// Throws Error (where: `file`, and the key path of a repeated key) on a file that cannot be read,
// is too large or too deep, is not JSON, or repeats a key.
nlohmann::json read_json_document(const std::filesystem::path& path);
nlohmann::json parse_json_document(const std::string& text, const std::string& file);

}  // namespace stereoguide
