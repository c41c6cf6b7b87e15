#include "plain_yaml.hpp"

#include <charconv>
#include <cmath>
#include <set>

#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::plain_yaml {

namespace {

// A rig file has a few hundred nodes; YAML aliases can make a small text expand to billions
// ("billion laughs"), so the walk stops at this many.
constexpr long kMaxNodes = 100000;  // the message below says it

// yaml-cpp keeps every entry of a map and answers lookups with the first: refuse a repeated key
// instead, so what a user edited last is never silently ignored.
void check_unique_keys(const YAML::Node& node, const std::string& path, const std::string& file,
                       long& budget) {
  if (--budget < 0)
    throw Error("more than 100000 YAML nodes (aliases expanding?): not a calibration file", file);
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("?");
      const std::string here = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) throw Error("key given twice: " + key, file + ":" + here);
      check_unique_keys(entry.second, here, file, budget);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_unique_keys(node[i], path + "[" + std::to_string(i) + "]", file, budget);
  }
}

}  // namespace

YAML::Node parse(const std::string& text, const std::string& file) {
  check_document_bounds(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error("not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")",
                file);
  }
  if (!root.IsMap()) throw Error("expected a YAML map of keys at the top level", file);
  long budget = kMaxNodes;
  check_unique_keys(root, "", file, budget);
  return root;
}

YAML::Node load(const std::filesystem::path& path) {
  return parse(read_document_text(path), path.string());
}

bool has(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return false;
  const YAML::Node node = map[key];
  return node.IsDefined() && !node.IsNull();
}

YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& file,
                   const std::string& key_path) {
  if (!has(map, key)) throw Error("missing key " + key, file + ":" + key_path);
  return map[key];
}

double number(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error("must be a number", where);
  double value = 0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error("must be a number, got '" + node.Scalar() + "'", where);
  }
  if (!std::isfinite(value)) throw Error("must be finite, got '" + node.Scalar() + "'", where);
  return value;
}

int positive_int(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error("must be an integer (pixels)", where);
  long long value = 0;
  const std::string& s = node.Scalar();
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size())
    throw Error("must be an integer (pixels), got '" + s + "'", where);
  if (value <= 0 || value > 100000) throw Error("must be in [1, 100000] (pixels), got " + s, where);
  return static_cast<int>(value);
}

std::string text(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error("must be a string", where);
  return node.Scalar();
}

std::vector<double> numbers(const YAML::Node& node, const std::string& where, int count) {
  if (!node.IsSequence()) throw Error("must be a list of numbers", where);
  if (count >= 0 && node.size() != static_cast<std::size_t>(count)) {
    throw Error(
        "must have " + std::to_string(count) + " numbers, got " + std::to_string(node.size()),
        where);
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(number(node[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::MatrixXd rows_cols_data(const YAML::Node& node, const std::string& where, int rows,
                               int cols) {
  if (!node.IsMap()) throw Error("must be a map with rows, cols and data", where);
  for (const char* key : {"rows", "cols", "data"})
    if (!has(node, key)) throw Error(std::string("missing key ") + key, where + "." + key);
  const int r = positive_int(node["rows"], where + ".rows");
  const int c = positive_int(node["cols"], where + ".cols");
  if (r != rows || c != cols) {
    throw Error("must be " + std::to_string(rows) + "x" + std::to_string(cols) + ", got " +
                    std::to_string(r) + "x" + std::to_string(c),
                where);
  }
  const std::vector<double> data = numbers(node["data"], where + ".data", rows * cols);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = data[static_cast<std::size_t>(i * cols + j)];
  return m;
}

Eigen::MatrixXd nested_rows(const YAML::Node& node, const std::string& where, int rows, int cols) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(rows))
    throw Error("must be " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers",
                where);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const std::vector<double> row =
        numbers(node[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]", cols);
    for (int j = 0; j < cols; ++j) m(i, j) = row[static_cast<std::size_t>(j)];
  }
  return m;
}

std::string format_number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string s(buffer, ec == std::errc() ? end : buffer);
  // PyYAML (Kalibr's reader) takes a YAML 1.1 float only with a '.': "1e-05" would be a string.
  if (s.find_first_of(".n") != std::string::npos) return s;  // has a dot, or nan/inf
  const auto e = s.find('e');
  return e == std::string::npos ? s + ".0" : s.insert(e, ".0");
}

std::string format_list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + format_number(values[i]);
  return s + "]";
}

}  // namespace stereoguide::plain_yaml
