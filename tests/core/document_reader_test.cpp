// The validated reader (core/document_reader.hpp): bounds before any parser, FileStorage's
// integer narrowing and repeated keys refused, matrix data checked against their dt.
#include "stereoguide/core/document_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <vector>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/json_document.hpp"
#include "support/test_support.hpp"

namespace stereoguide {
namespace {

using testing::ScratchDir;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(DocumentReader, MeasuresNestingInYamlJsonAndXml) {
  EXPECT_EQ(document_depth("%YAML:1.0\na: 1\nb: [1, 2]\n"), 2);
  EXPECT_EQ(document_depth("%YAML:1.0\nM1: !!opencv-matrix\n  rows: 1\n  data: [ 1. ]\n"), 3);
  EXPECT_EQ(document_depth("{\"a\": {\"b\": [1, 2]}}"), 3);
  EXPECT_EQ(
      document_depth("<?xml version=\"1.0\"?>\n<opencv_storage><a>1</a><b/></opencv_storage>"), 2);
  // Brackets inside strings and comments never hide nesting; an opening one still counts.
  EXPECT_EQ(document_depth("%YAML:1.0\na: \"]]]\" # ]]]\nb: [[1]]\n"), 3);
}

TEST(DocumentReader, RefusesDeepNestingBeforeAnyParserSeesIt) {
  const DocumentLimits limits;
  const std::string flow = "%YAML:1.0\na: " + repeat("[", 50000) + repeat("]", 50000) + "\n";
  const std::string dashes = "%YAML:1.0\na:\n  " + repeat("- ", 50000) + "1\n";
  std::string indented = "%YAML:1.0\n";
  for (int i = 0; i < 200; ++i) indented += std::string(static_cast<std::size_t>(i), ' ') + "k:\n";
  const std::string json = repeat("{\"a\":", 50000) + "1" + repeat("}", 50000);
  const std::string xml = "<?xml version=\"1.0\"?>\n" + repeat("<a>", 50000);
  for (const std::string* text :
       std::vector<const std::string*>{&flow, &dashes, &indented, &json, &xml}) {
    const std::string what = error_of([&] { check_document_bounds(*text, "f.yaml", limits); });
    EXPECT_NE(what.find("nested more than 64 levels deep"), std::string::npos) << what;
    EXPECT_NE(what.find("(f.yaml)"), std::string::npos) << what;
  }
  EXPECT_NE(error_of([] {
              check_document_bounds("a: 1\n", "f.yaml", {.max_bytes = 3, .max_depth = 64});
            }).find("too large"),
            std::string::npos);
}

TEST(DocumentReader, RefusesIntegersFileStorageWouldNarrowOrReadAsOctal) {
  const auto refused = [](const std::string& value, const std::string& words) {
    const std::string what = error_of(
        [&] { parse_file_storage("%YAML:1.0\nimage_width: " + value + "\n", "rig.yaml"); });
    EXPECT_NE(what.find(words), std::string::npos) << value << ": " << what;
    EXPECT_NE(what.find("(rig.yaml:image_width)"), std::string::npos) << what;
  };
  refused("4294967936", "out of range");
  refused("-2147483649", "out of range");
  refused("18446744073709551616", "out of range");
  refused("0x100000000", "out of range");
  refused("0640", "leading zero");
  for (const std::string ok : {"640", "-2147483648", "2147483647", "0", "0x10", "1e10", "640.5"}) {
    EXPECT_NO_THROW(parse_file_storage("%YAML:1.0\nimage_width: " + ok + "\n", "rig.yaml")) << ok;
  }
  const cv::FileStorage fs = parse_file_storage("%YAML:1.0\na: 2147483647\nb: 0x10\n", "x");
  EXPECT_EQ(static_cast<int>(fs["a"]), 2147483647);
  EXPECT_EQ(static_cast<int>(fs["b"]), 16);
  // Strings, comments and keys are not numbers.
  EXPECT_NO_THROW(parse_file_storage(
      "%YAML:1.0\nname: \"4294967936\"\n# 0640\n0123: 1\nlist: [ 1, 2 ]\n", "x"));
}

TEST(DocumentReader, RefusesAKeyGivenTwiceAtAnyLevel) {
  EXPECT_NE(error_of([] {
              parse_file_storage("%YAML:1.0\na: 1\nb: 2\na: 3\n", "r.yaml");
            }).find("key given twice (the second would be ignored) (r.yaml:a)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              parse_file_storage("%YAML:1.0\nlist:\n  - { x: 1, x: 2 }\n", "s.yaml");
            }).find("(s.yaml:list[0].x)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              parse_file_storage("{\"a\": {\"b\": 1, \"b\": 2}}", "s.json");
            }).find("(s.json:a.b)"),
            std::string::npos);
}

// OpenCV 4.6's YAML parser never returns on these (the first was found by fuzz_scene_reader; its
// whole input is fuzz/corpus/fuzz_scene_reader/regression-opencv-yaml-parser-hang): each is
// refused before FileStorage sees it, naming the line.
TEST(DocumentReader, RefusesYamlStreamsOnWhichFileStorageNeverReturns) {
  const std::pair<std::string, std::string> refused[] = {
      {"%YAML:1.0\n t:0\n--\n-", "first key must start a line of its own at column 0 (line 2)"},
      {"%YAML:1.0\n--- a: 1\n-\n", "first key must start a line of its own at column 0 (line 2)"},
      {"%YAML:1.0\na: 1\n...\n-x\n", "text after the document's end marker `...` (line 4)"},
      {"%YAML:1.0\na: 1\n... -\n", "a second YAML document (line 3)"},
      {"%YAML:1.0\na: 1\n---\n-\n", "a second YAML document (line 3)"},
      {"%YAML:1.0\n---\n---\na: 1\n", "a second `---` (line 3) before any key"},
      {"%YAML:1.\n---\n %:0\nn---\ne",
       "first key must start a line of its own at column 0 (line 3)"},
      {std::string("%YAML:1.0\na: 1\n\0\n", 17), "byte 0 on line 3: not a text file"},
  };
  for (const auto& [text, message] : refused)
    EXPECT_NE(error_of([&] { parse_file_storage(text, "s.yaml"); }).find(message),
              std::string::npos)
        << text << " -> " << error_of([&] { parse_file_storage(text, "s.yaml"); });
  // What FileStorage itself writes, and hand-written files around the same rules, still parse.
  for (const std::string ok :
       {"%YAML:1.0\n---\na: 1\nb:\n   - 1\n   - 2\n", "%YAML:1.0\n# c\n\na: 1\n...\n# end\n",
        "%YAML:1.0\n--- # start\na: { b: 1 }\n", "{\"a\": 1}"})
    EXPECT_NO_THROW(parse_file_storage(ok, "s.yaml")) << ok;
}

cv::Mat matrix(const std::string& dt, const std::string& data, int rows = 1, int cols = 3) {
  const std::string text = "%YAML:1.0\nM: !!opencv-matrix\n  rows: " + std::to_string(rows) +
                           "\n  cols: " + std::to_string(cols) + "\n  dt: " + dt + "\n  data: [ " +
                           data + " ]\n";
  const cv::FileStorage fs = parse_file_storage(text, "rig.yaml");
  return read_file_storage_matrix(fs["M"], "rig.yaml:M");
}

TEST(DocumentReader, MatrixDataAreReadAsWrittenAndMustFitTheirType) {
  // 600 in an 8-bit matrix: OpenCV would saturate it to 255.
  const std::string what = error_of([] { matrix("u", "600, 0, 1"); });
  EXPECT_NE(what.find("value 600 (element 0) does not fit dt 'u' (8-bit unsigned)"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("(rig.yaml:M)"), std::string::npos) << what;
  EXPECT_NE(error_of([] { matrix("i", "1.5, 0, 1"); }).find("does not fit dt 'i'"),
            std::string::npos);
  EXPECT_NE(error_of([] { matrix("f", "1e300, 0, 1"); }).find("32-bit float"), std::string::npos);
  EXPECT_NE(error_of([] { matrix("\"3d\"", "1, 2, 3"); }).find("one-channel"), std::string::npos);
  EXPECT_NE(error_of([] { matrix("d", "1, 2"); }).find("2 data values for 1x3"), std::string::npos);
  // Exactly representable: converted without change (a float matrix keeps the decimal written).
  const cv::Mat u = matrix("u", "255, 0, 7");
  EXPECT_EQ(u.type(), CV_64F);
  EXPECT_EQ(u.at<double>(0, 0), 255.0);
  EXPECT_EQ(matrix("f", "0.1, 2, 3").at<double>(0, 0), 0.1);
  const cv::Mat d = matrix("d", "1, 2, 3, 4, 5, 6", 2, 3);
  EXPECT_EQ(d.rows, 2);
  EXPECT_EQ(d.at<double>(1, 2), 6.0);
  // A plain list of numbers is a 1×N matrix.
  const cv::FileStorage fs = parse_file_storage("%YAML:1.0\nD: [ 0.1, -0.2, 0, 0, 0 ]\n", "r");
  EXPECT_EQ(read_file_storage_matrix(fs["D"], "r:D").cols, 5);
}

TEST(DocumentReader, ReadsOnlyRegularReadableFilesWithinTheSizeBound) {
  ScratchDir dir;
  EXPECT_NE(error_of([&] { read_document_text(dir / "missing.yaml"); }).find("file not found"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { read_document_text(dir.path()); }).find("not a regular file: a directory"),
      std::string::npos);
  std::ofstream(dir / "big.yaml") << std::string(2000, 'x');
  EXPECT_NE(error_of([&] {
              read_document_text(dir / "big.yaml", {.max_bytes = 1000, .max_depth = 64});
            }).find("file too large"),
            std::string::npos);
  EXPECT_EQ(read_document_text(dir / "big.yaml").size(), 2000u);
}

TEST(JsonDocument, RefusesARepeatedKeyDeepNestingAndBrokenJson) {
  EXPECT_NE(error_of([] {
              parse_json_document(R"({"moves": [{"delta_m": [0, 0, 0], "delta_m": [1, 0, 0]}]})",
                                  "m.json");
            }).find("key given twice (the first would be ignored) (m.json:moves.delta_m)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              parse_json_document(repeat("[", 100000), "m.json");
            }).find("nested more than 64 levels deep"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_json_document("{\"a\": }", "m.json"); }).find("not valid JSON"),
            std::string::npos);
  const auto j = parse_json_document(R"({"a": {"b": 1}, "c": {"b": 2}})", "m.json");
  EXPECT_EQ(j["c"]["b"], 2);  // the same key in different objects is fine
}

}  // namespace
}  // namespace stereoguide
