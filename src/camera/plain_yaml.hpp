#pragma once
// Plain YAML (no `%YAML:1.0` header: ROS camera_info, Kalibr camchain) read with yaml-cpp after
// core/document_reader.hpp's bounds check, so a hostile file never reaches the recursive parser.
// Internal to the camera module. Every error names the file and the key path ("cam1.intrinsics").
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace stereoguide::plain_yaml {

// The parsed text: bounds-checked, parsed, a key given twice in any map refused. Throws Error
// naming `file` (and the line for a syntax error).
YAML::Node parse(const std::string& text, const std::string& file);

// read_document_text + parse.
YAML::Node load(const std::filesystem::path& path);

// A top-level (or nested) map key that is present and not null.
bool has(const YAML::Node& map, const std::string& key);

// `map[key]`, required; Error "missing key <key>" at "<file>:<key_path>".
YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& file,
                   const std::string& key_path);

double number(const YAML::Node& node, const std::string& where);
int positive_int(const YAML::Node& node, const std::string& where);
std::string text(const YAML::Node& node, const std::string& where);
// A flow or block sequence of numbers; `count` < 0 accepts any length.
std::vector<double> numbers(const YAML::Node& node, const std::string& where, int count = -1);
// A `{rows, cols, data}` map (camera_calibration_parsers' matrices) of the given shape.
Eigen::MatrixXd rows_cols_data(const YAML::Node& node, const std::string& where, int rows,
                               int cols);
// A sequence of `rows` sequences of `cols` numbers (Kalibr's T_cn_cnm1).
Eigen::MatrixXd nested_rows(const YAML::Node& node, const std::string& where, int rows, int cols);

// Shortest text that reads back as exactly `value` (std::to_chars), always with a '.' so every
// YAML reader (PyYAML's YAML 1.1 rules included) takes it for a float.
std::string format_number(double value);
// "[a, b, c]" of format_number.
std::string format_list(const std::vector<double>& values);

}  // namespace stereoguide::plain_yaml
