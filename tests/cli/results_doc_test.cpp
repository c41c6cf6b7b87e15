// Side effects (DESIGN.md "Side effects"): the Monte-Carlo commands write a results document only
// when --results-doc names one. Run inside a directory laid out like a clone (docs/results.md
// present), every one of them leaves that document and its figure folder untouched, so running a
// command in a clone leaves `git status` clean.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every file under `root`, relative, with its content: the state `git status` would compare.
std::vector<std::pair<std::string, std::string>> tree_of(const fs::path& root) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file())
      files.emplace_back(fs::relative(e.path(), root).string(), read_text(e.path()));
  std::sort(files.begin(), files.end());
  return files;
}

struct Case {
  const char* name;
  std::vector<std::string> args;
};

TEST(ResultsDocCli, NoCommandWritesTheResultsDocumentOfTheCurrentDirectoryUnasked) {
  const std::vector<Case> cases{
      {"sim stairs",
       {"sim", "stairs", "--trials", "1", "--strategy", "staged", "--perception", "synthetic",
        "--threads", "1", "--json", "out.json"}},
      {"sim grasp",
       {"sim", "grasp", "--trials", "1", "--speed-mps", "0.2", "--perception", "synthetic",
        "--threads", "1", "--json", "out.json"}},
      {"sim handeye",
       {"sim", "handeye", "--trials", "1", "--focal-mm", "45", "--mode", "static", "--corners",
        "analytic", "--threads", "1", "--json", "out.json"}},
      {"sim stair-accuracy",
       {"sim", "stair-accuracy", "--detections", "1", "--distances", "2", "--no-sgbm", "--threads",
        "1", "--json", "out.json"}},
  };
  for (const Case& c : cases) {
    ScratchDir dir;
    fs::create_directories(dir / "docs" / "results");
    {
      std::ofstream(dir / "docs" / "results.md") << "# Results\n\n<!-- BEGIN sim stairs "
                                                    "(synthetic) -->\nold\n<!-- END sim stairs "
                                                    "(synthetic) -->\n";
      std::ofstream(dir / "docs" / "results" / "figure.png") << "not a png";
    }
    const auto before = tree_of(dir / "docs");
    const auto r = run_cli(c.args, dir.path());
    ASSERT_EQ(r.exit_code, 0) << c.name << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir / "out.json")) << c.name;
    EXPECT_EQ(tree_of(dir / "docs"), before) << c.name << " changed docs/";
  }
}

// Asked for, the document is written where it is named, and a bad name fails before the run.
TEST(ResultsDocCli, WrittenOnlyWhereNamedAndABadNameFailsBeforeTheRun) {
  ScratchDir dir;
  const std::vector<std::string> run{
      "sim", "stair-accuracy", "--detections", "1", "--distances", "2", "--no-sgbm", "--threads",
      "1",   "--json",         "out.json"};
  auto asked = run;
  asked.insert(asked.end(), {"--results-doc", "mine.md"});
  const auto r = run_cli(asked, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(dir / "mine.md").find("<!-- BEGIN sim stair-accuracy"), std::string::npos);

  auto bad = run;
  bad.back() = "bad.json";
  bad.insert(bad.end(), {"--results-doc", "missing/results.md"});
  const auto b = run_cli(bad, dir.path());
  EXPECT_EQ(b.exit_code, 1) << b.err;
  EXPECT_NE(b.err.find("--results-doc"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

}  // namespace
}  // namespace stereoguide::testing
