#include "stereoguide/core/document_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace fs = std::filesystem;

std::string read_document_text(const fs::path& path, const DocumentLimits& limits) {
  const std::string file = path.string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) throw Error("file not found", file);
    throw Error(std::string("cannot read: ") + std::strerror(errno), file);
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw Error(std::string("cannot read: ") + std::strerror(errno), file);
  if (S_ISDIR(st.st_mode)) throw Error("not a regular file: a directory", file);
  if (!S_ISREG(st.st_mode)) throw Error("not a regular file", file);
  if (static_cast<std::uintmax_t>(st.st_size) > limits.max_bytes)
    throw Error("file too large (" + std::to_string(st.st_size) + " bytes; at most " +
                    std::to_string(limits.max_bytes) + ")",
                file);
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(std::string("cannot read: ") + std::strerror(errno), file);
    if (n == 0) break;  // the file shrank while being read
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

namespace {

bool starts_xml(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text[first] == '<';
}

bool starts_json(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && (text[first] == '{' || text[first] == '[');
}

// XML elements open with `<name`, close with `</name>` or `/>`; `<?…?>`, `<!…>` do not nest.
int xml_depth(std::string_view text, int* line_of_max) {
  int depth = 0, deepest = 0, line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<' || i + 1 >= text.size()) continue;
    const char next = text[i + 1];
    if (next == '/') {
      depth = std::max(0, depth - 1);
    } else if (next != '?' && next != '!') {
      const auto close = text.find('>', i);
      const bool self_closing =
          close != std::string_view::npos && close > 0 && text[close - 1] == '/';
      if (!self_closing && ++depth > deepest) {
        deepest = depth;
        if (line_of_max) *line_of_max = line;
      }
    }
  }
  return deepest;
}

// YAML (block and flow) and JSON. Errs on the deep side wherever the syntax is ambiguous: an
// opening bracket always counts (also inside a string or a comment); a closing one only outside
// strings and comments. Block nesting is the stack of indentations plus the `- ` items that open
// a line.
int yaml_json_depth(std::string_view text, int* line_of_max) {
  const bool yaml = !starts_json(text);
  std::vector<std::size_t> indents;
  int flow = 0, deepest = 0, line = 1;
  char quote = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t end = std::min(text.find('\n', i), text.size());
    std::string_view row = text.substr(i, end - i);
    int block = 0;
    std::size_t pos = 0;
    if (flow == 0 && quote == 0 && yaml) {
      const std::size_t indent = std::min(row.find_first_not_of(' '), row.size());
      pos = indent;
      const bool content = pos < row.size() && row[pos] != '#' && row[pos] != '\r';
      if (content) {
        while (!indents.empty() && indents.back() > indent) indents.pop_back();
        if (indents.empty() || indents.back() < indent) indents.push_back(indent);
      }
      block = static_cast<int>(indents.size());
      while (pos < row.size() && row[pos] == '-' &&
             (pos + 1 == row.size() || row[pos + 1] == ' ' || row[pos + 1] == '\r')) {
        ++block;
        pos = std::min(row.find_first_not_of(' ', pos + 1), row.size());
      }
    } else {
      block = static_cast<int>(indents.size());
    }
    int line_max = block + flow;
    bool comment = false;
    for (; pos < row.size(); ++pos) {
      const char c = row[pos];
      if (c == '[' || c == '{') {
        ++flow;
        line_max = std::max(line_max, block + flow);
        continue;
      }
      if (comment) continue;
      if (quote) {
        if (c == '\\' && quote == '"') {
          ++pos;
        } else if (c == quote) {
          quote = 0;
        }
        continue;
      }
      if (c == '"' || c == '\'') {
        quote = c;
      } else if (yaml && c == '#' && (pos == 0 || row[pos - 1] == ' ' || row[pos - 1] == '\t')) {
        comment = true;
      } else if (c == ']' || c == '}') {
        flow = std::max(0, flow - 1);
      }
    }
    if (line_max > deepest) {
      deepest = line_max;
      if (line_of_max) *line_of_max = line;
    }
    ++line;
    i = end + 1;
  }
  return deepest;
}

}  // namespace

int document_depth(std::string_view text) {
  return starts_xml(text) ? xml_depth(text, nullptr) : yaml_json_depth(text, nullptr);
}

void check_document_bounds(std::string_view text, const std::string& file,
                           const DocumentLimits& limits) {
  if (text.size() > limits.max_bytes)
    throw Error("file too large (" + std::to_string(text.size()) + " bytes; at most " +
                    std::to_string(limits.max_bytes) + ")",
                file);
  int line = 0;
  const int depth = starts_xml(text) ? xml_depth(text, &line) : yaml_json_depth(text, &line);
  if (depth > limits.max_depth)
    throw Error("nested more than " + std::to_string(limits.max_depth) + " levels deep (line " +
                    std::to_string(line) + ")",
                file);
}

namespace {

bool token_char(char c) {
  return !(c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',' || c == '[' || c == ']' ||
           c == '{' || c == '}' || c == ':' || c == '"' || c == '\'' || c == '<' || c == '>' ||
           c == '#');
}

// FileStorage reads an integer literal with strtol(…, 0) into an int: a value beyond 32 bits
// wraps (4294967936 → 640) and a leading zero means octal (0640 → 416). Checked on the text, as
// 64-bit numbers, before FileStorage narrows anything.
void check_integer_literals(std::string_view text, const std::string& file) {
  const bool xml = starts_xml(text);
  const bool yaml = !starts_json(text) && !xml;
  std::string last_key;
  int line = 1;
  char quote = 0;
  bool comment = false;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      ++i;
      continue;
    }
    if (comment) {
      ++i;
      continue;
    }
    if (quote) {
      if (c == '\\' && quote == '"')
        ++i;
      else if (c == quote)
        quote = 0;
      ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
      ++i;
      continue;
    }
    if (yaml && c == '#' &&
        (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      comment = true;
      ++i;
      continue;
    }
    if (!token_char(c)) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && token_char(text[end])) ++end;
    const std::string_view token = text.substr(i, end - i);
    std::size_t after = end;
    while (after < text.size() && (text[after] == ' ' || text[after] == '\t')) ++after;
    if (after < text.size() && text[after] == ':') {
      last_key = std::string(token);
      i = end;
      continue;
    }
    // Only a whole scalar is a number: `take 07` is a string (YAML/JSON); XML data are
    // space-separated numbers.
    std::size_t before = i;
    while (before > 0 && (text[before - 1] == ' ' || text[before - 1] == '\t')) --before;
    const char left = before == 0 ? '\n' : text[before - 1];
    const char right = after < text.size() ? text[after] : '\n';
    const bool whole = xml ? true
                           : (left == ':' || left == '[' || left == ',' || left == '{' ||
                              left == '-' || left == '\n') &&
                                 (right == ',' || right == ']' || right == '}' || right == '\n' ||
                                  right == '\r' || right == '#');
    if (!whole || (left == '-' && before >= 2 && text[before - 2] != ' ' &&
                   text[before - 2] != '\n' && text[before - 2] != '\t')) {
      i = end;
      continue;
    }
    std::string_view digits = token;
    const bool negative = !digits.empty() && digits[0] == '-';
    if (!digits.empty() && (digits[0] == '-' || digits[0] == '+')) digits.remove_prefix(1);
    int base = 10;
    if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
      digits.remove_prefix(2);
      base = 16;
    }
    const bool integer =
        !digits.empty() && std::all_of(digits.begin(), digits.end(), [base](char d) {
          return base == 16 ? std::isxdigit(static_cast<unsigned char>(d)) != 0
                            : std::isdigit(static_cast<unsigned char>(d)) != 0;
        });
    if (integer) {
      const std::string where =
          file + ":" + (last_key.empty() ? "line " + std::to_string(line) : last_key);
      if (base == 10 && digits.size() > 1 && digits[0] == '0')
        throw Error("integer " + std::string(token) + " on line " + std::to_string(line) +
                        " has a leading zero, which FileStorage reads as octal: write it without",
                    where);
      std::uint64_t magnitude = 0;
      const auto [ptr, ec] =
          std::from_chars(digits.data(), digits.data() + digits.size(), magnitude, base);
      const std::uint64_t limit = negative ? std::uint64_t{1} << 31 : (std::uint64_t{1} << 31) - 1;
      if (ec != std::errc() || ptr != digits.data() + digits.size() || magnitude > limit)
        throw Error("integer " + std::string(token) + " on line " + std::to_string(line) +
                        " is out of range (FileStorage holds 32-bit integers: -2147483648 to "
                        "2147483647)",
                    where);
    }
    i = end;
  }
}

// OpenCV 4.6's YAML parser loops forever on some malformed streams: its stream loop neither
// advances nor fails on a '-' that does not begin '---' after the first document, and a root
// that starts past column 0 ends that document early, so the parser resumes mid-line (the fuzzer
// found `%YAML:1.0\n t:0\n--\n-`). A root at column 0 ends only at `...` or the end of the
// text, so one document whose root starts at column 0, with nothing after a closing `...`, never
// reaches that loop; every file stereoguide, OpenCV or a user writes by hand is one. A NUL byte
// makes FileStorage read a line short: no text file has one.
void check_single_yaml_document(std::string_view text, const std::string& file) {
  if (const auto nul = text.find('\0'); nul != std::string_view::npos)
    throw Error("byte 0 on line " +
                    std::to_string(1 + std::count(text.begin(), text.begin() + nul, '\n')) +
                    ": not a text file",
                file);
  if (starts_json(text) || starts_xml(text)) return;
  const auto blank_or_comment = [](std::string_view row) {
    const auto first = row.find_first_not_of(" \r");
    return first == std::string_view::npos || row[first] == '#';
  };
  // `---` or `...` alone on its line, with spaces or a comment after it.
  const auto marker = [&](std::string_view row, std::string_view mark) {
    return row.substr(0, 3) == mark && blank_or_comment(row.substr(3));
  };
  bool started = false, content = false, ended = false;
  int line = 0;
  for (std::size_t i = 0; i < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', i), text.size());
    const std::string_view row = text.substr(i, end - i);
    i = end + 1;
    if (blank_or_comment(row)) continue;
    const std::string at = " (line " + std::to_string(line + 1) + ")";
    if (ended)
      throw Error("text after the document's end marker `...`" + at +
                      ": a FileStorage file holds one YAML document",
                  file);
    if (!content) {
      // A directive (%YAML:1.0) only before `---`: after it, FileStorage parses what follows as
      // the root, wherever it starts.
      if (!started && row[row.find_first_not_of(' ')] == '%') continue;
      if (marker(row, "---")) {
        if (started) throw Error("a second `---`" + at + " before any key", file);
        started = true;
        continue;
      }
      if (row[0] == ' ' || row[0] == '\r' || row.substr(0, 3) == "---")
        throw Error("the document's first key must start a line of its own at column 0" + at, file);
      content = true;
      continue;
    }
    if (marker(row, "...")) {
      ended = true;
      continue;
    }
    if (row.substr(0, 3) == "---" || row.substr(0, 3) == "...")
      throw Error("a second YAML document" + at + ": a FileStorage file holds one", file);
  }
}

void check_unique_keys(const cv::FileNode& node, const std::string& path, const std::string& file) {
  if (node.isMap()) {
    std::set<std::string> seen;
    for (const std::string& key : node.keys()) {
      const std::string child = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second)
        throw Error("key given twice (the second would be ignored)", file + ":" + child);
    }
    for (const cv::FileNode& child : node) {
      const std::string name = child.name();
      check_unique_keys(child, path.empty() ? name : path + "." + name, file);
    }
  } else if (node.isSeq()) {
    int i = 0;
    for (const cv::FileNode& child : node)
      check_unique_keys(child, path + "[" + std::to_string(i++) + "]", file);
  }
}

}  // namespace

cv::FileStorage parse_file_storage(const std::string& text, const std::string& file) {
  check_single_yaml_document(text, file);
  check_integer_literals(text, file);
  cv::FileStorage storage;
  try {
    storage.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    // OpenCV 4 wants YAML to start with the "%YAML:1.0" directive; say so when it is absent.
    const bool yaml = !starts_json(text) && !starts_xml(text);
    const std::string hint = yaml && text.rfind("%YAML", 0) != 0
                                 ? " (the first line of a FileStorage YAML file must be %YAML:1.0)"
                                 : "";
    throw Error("malformed file, OpenCV FileStorage cannot parse it: " + e.err + hint, file);
  } catch (const std::exception& e) {
    // FileStorage lets some C++ exceptions out of its parser (std::length_error for a matrix
    // whose size key has no value, found by fuzz_rig_reader).
    throw Error(std::string("malformed file, OpenCV FileStorage failed on it (") + e.what() + ")",
                file);
  }
  if (!storage.isOpened())
    throw Error("not a FileStorage file (YAML starting with %YAML:1.0, JSON or XML)", file);
  check_unique_keys(storage.root(), "", file);
  return storage;
}

cv::FileStorage open_file_storage(const fs::path& path, const DocumentLimits& limits) {
  const std::string text = read_document_text(path, limits);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error("empty file", path.string());
  check_document_bounds(text, path.string(), limits);
  return parse_file_storage(text, path.string());
}

namespace {

double matrix_number(const cv::FileNode& n, const std::string& where, int index) {
  if (!n.isInt() && !n.isReal())
    throw Error("element " + std::to_string(index) + " is not a number", where);
  const double v = n.isInt() ? static_cast<double>(static_cast<int>(n)) : static_cast<double>(n);
  if (!std::isfinite(v)) throw Error("has a non-finite value", where);
  return v;
}

// The range a FileStorage `dt` code holds exactly ('d': every finite double).
struct ElementType {
  char code;
  const char* name;
  double lo, hi;
  bool integer;
};

constexpr ElementType kElementTypes[] = {
    {'u', "8-bit unsigned", 0, 255, true},
    {'c', "8-bit signed", -128, 127, true},
    {'w', "16-bit unsigned", 0, 65535, true},
    {'s', "16-bit signed", -32768, 32767, true},
    {'i', "32-bit signed", -2147483648.0, 2147483647.0, true},
    {'f', "32-bit float", -std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
     false},
    {'d', "64-bit float", -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
     false},
};

}  // namespace

cv::Mat read_file_storage_matrix(const cv::FileNode& node, const std::string& where) {
  if (node.empty() || node.isNone()) throw Error("missing", where);
  if (node.isSeq()) {
    cv::Mat m(1, static_cast<int>(node.size()), CV_64F);
    int i = 0;
    for (const cv::FileNode& e : node) {
      m.at<double>(0, i) = matrix_number(e, where, i);
      ++i;
    }
    if (m.cols == 0) throw Error("is an empty list", where);
    return m;
  }
  if (!node.isMap())
    throw Error("must be a matrix (!!opencv-matrix or a list of numbers), got a scalar or string",
                where);
  const cv::FileNode rows_node = node["rows"], cols_node = node["cols"], dt_node = node["dt"],
                     data = node["data"];
  if (!rows_node.isInt() || !cols_node.isInt() || !dt_node.isString() || !data.isSeq())
    throw Error("not an OpenCV matrix (!!opencv-matrix with integer rows and cols, dt, data list)",
                where);
  const int rows = static_cast<int>(rows_node), cols = static_cast<int>(cols_node);
  if (rows < 1 || cols < 1 || rows > 10000 || cols > 10000)
    throw Error("rows and cols must be in [1, 10000], got " + std::to_string(rows) + "x" +
                    std::to_string(cols),
                where);
  std::string dt = static_cast<std::string>(dt_node);
  if (dt.size() == 2 && dt[0] == '1') dt = dt.substr(1);
  const ElementType* type = nullptr;
  for (const ElementType& t : kElementTypes)
    if (dt.size() == 1 && dt[0] == t.code) type = &t;
  if (!type)
    throw Error("dt '" + dt + "' is not a one-channel OpenCV element type (u c w s i f d)", where);
  if (data.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
    throw Error("has " + std::to_string(data.size()) + " data values for " + std::to_string(rows) +
                    "x" + std::to_string(cols),
                where);
  cv::Mat m(rows, cols, CV_64F);
  int i = 0;
  for (const cv::FileNode& e : data) {
    const double v = matrix_number(e, where, i);
    const bool fits = v >= type->lo && v <= type->hi && (!type->integer || v == std::floor(v));
    if (!fits) {
      std::ostringstream what;
      what << "value " << v << " (element " << i << ") does not fit dt '" << type->code << "' ("
           << type->name << "): OpenCV would change it; write the matrix with dt: d";
      throw Error(what.str(), where);
    }
    m.at<double>(i / cols, i % cols) = v;
    ++i;
  }
  return m;
}

}  // namespace stereoguide
