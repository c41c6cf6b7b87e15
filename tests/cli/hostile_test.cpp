// Hostile input through the CLI contract (docs/reliability.md): every class of bad input, output
// path and fault, each asserting the exit code, the first line of stderr, and that every file that
// existed before the run is byte-identical after it (and no temporary is left behind).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(SG_TEST_DATA_DIR).parent_path().parent_path() / "scenes";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// `text` with its first `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.substr(0, at) + to + text.substr(at + from.size());
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// Everything under a directory: regular files by content, symlinks by target, others by type.
using Snapshot = std::map<std::string, std::string>;
void snapshot_into(const fs::path& root, const fs::path& dir, Snapshot& s) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().lexically_relative(root).string();
    const fs::file_status st = e.symlink_status();  // never follows a link (loops included)
    if (fs::is_symlink(st)) {
      s[name] = "symlink -> " + fs::read_symlink(e.path()).string();
    } else if (fs::is_regular_file(st)) {
      s[name] = slurp(e.path());
    } else if (fs::is_directory(st)) {
      s[name] = "directory";
      snapshot_into(root, e.path(), s);
    } else if (fs::is_character_file(st)) {
      s[name] = "character device";
    } else if (fs::is_fifo(st)) {
      s[name] = "fifo";
    } else {
      s[name] = "other";
    }
  }
}

Snapshot snapshot(const fs::path& dir) {
  Snapshot s;
  snapshot_into(dir, dir, s);
  return s;
}

struct RunOptions {
  std::optional<fs::path> stdout_path = {};  // instead of a capture file (a device, /dev/full)
  std::optional<rlim_t> file_size_limit = {};
  std::optional<uid_t> uid = {};  // run as this user (needs root)
};

// run_cli with the extras a fault needs: stdout on a given file, a file-size limit (SIGXFSZ
// ignored, as Python and many CI runners leave it), another user.
CliResult run(const std::vector<std::string>& args, const RunOptions& options = {}) {
  ScratchDir capture;
  const fs::path out_path = options.stdout_path.value_or(capture / "stdout");
  const fs::path err_path = capture / "stderr";
  if (options.uid) ::chown(capture.path().c_str(), *options.uid, *options.uid);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<std::string> copy = args;
    std::string exe = SG_CLI_PATH;
    std::vector<char*> argv{exe.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(127);
    if (options.file_size_limit) {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{*options.file_size_limit, *options.file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    if (options.uid && (::setgid(*options.uid) != 0 || ::setuid(*options.uid) != 0)) ::_exit(126);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (!options.stdout_path) r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

// A private device node (never the machine's /dev/null): (1, 3) null, (1, 7) full.
bool make_device(const fs::path& p, unsigned minor) {
  return ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

std::string matrix(int rows, int cols, const std::string& data, const std::string& dt = "d") {
  return "!!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: " + dt + "\n   data: [ " + data + " ]\n";
}

// A valid rig with a ground plane; `replace` substitutes text in it for one hostile variant.
std::string rig_text(const std::string& from = "", const std::string& to = "") {
  std::string s = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nM1: " +
                  matrix(3, 3, "600., 0., 320., 0., 600., 240., 0., 0., 1.") +
                  "D1: " + matrix(1, 5, "0., 0., 0., 0., 0.") +
                  "M2: " + matrix(3, 3, "600., 0., 320., 0., 600., 240., 0., 0., 1.") +
                  "D2: " + matrix(1, 5, "0., 0., 0., 0., 0.") +
                  "R: " + matrix(3, 3, "1., 0., 0., 0., 1., 0., 0., 0., 1.") +
                  "T: " + matrix(3, 1, "-0.09, 0., 0.") + "ground_plane: " +
                  matrix(1, 4, "0., -0.8829475928589269, -0.4694715627858908, 1.6");
  return from.empty() ? s : replaced(s, from, to);
}

// One hostile case: its arguments, and what must come out.
struct Expect {
  int exit_code;
  std::string stderr_starts;  // the first line of stderr starts with this
};

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    put(dir_ / "rig.yaml", rig_text());
    // Not images the commands could measure: every case below fails (or is refused) before the
    // images are decoded, or only needs them to exist.
    put(dir_ / "l.png", "left image bytes");
    put(dir_ / "r.png", "right image bytes");
  }
  fs::path p(const std::string& name) const { return dir_ / name; }
  std::string s(const std::string& name) const { return (dir_ / name).string(); }

  // Runs, then checks the exit code, stderr's first line and that nothing that existed changed.
  CliResult check(const std::vector<std::string>& args, const Expect& expect,
                  const RunOptions& options = {}) {
    const Snapshot before = snapshot(dir_.path());
    const CliResult r = run(args, options);
    EXPECT_EQ(r.exit_code, expect.exit_code) << r.err;
    EXPECT_EQ(first_line(r.err).substr(0, expect.stderr_starts.size()), expect.stderr_starts)
        << r.err;
    EXPECT_EQ(r.err.find(".tmp-"), std::string::npos) << "names a temporary: " << r.err;
    const Snapshot after = snapshot(dir_.path());
    for (const auto& [name, content] : before) {
      const auto it = after.find(name);
      EXPECT_TRUE(it != after.end() && it->second == content) << name << " changed or lost";
    }
    if (expect.exit_code != 0) {
      for (const auto& [name, content] : after)
        EXPECT_TRUE(before.count(name)) << name << " written by a failed run";
    }
    return r;
  }

  ScratchDir dir_;
};

// ---- 1. outputs that are not plain new files ----

TEST_F(Hostile, ADeviceOutputIsWrittenInPlaceNeverReplaced) {
  if (!make_device(p("nulldev"), 3)) GTEST_SKIP() << "mknod needs root";
  check({"rig", "--rig", s("rig.yaml"), "--json", s("nulldev")}, {0, ""});
  EXPECT_TRUE(fs::is_character_file(p("nulldev")));
}

TEST_F(Hostile, DashAndDevStdoutAreStdout) {
  for (const std::string target : {"-", "/dev/stdout"}) {
    const auto r = check({"rig", "--rig", s("rig.yaml"), "--json", target}, {0, ""});
    EXPECT_EQ(nlohmann::json::parse(r.out)["baseline_m"].get<double>(), 0.09) << target;
  }
}

TEST_F(Hostile, ASymlinkOutputWritesItsTargetAndStaysALink) {
  put(p("real.json"), "old");
  fs::create_symlink("real.json", p("link.json"));
  const Snapshot before = snapshot(dir_.path());
  const auto r = run({"rig", "--rig", s("rig.yaml"), "--json", s("link.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(p("link.json")));
  EXPECT_EQ(nlohmann::json::parse(slurp(p("real.json")))["baseline_m"].get<double>(), 0.09);
}

TEST_F(Hostile, TwoOutputsOnOneFileAreAUsageErrorBeforeAnyWork) {
  put(p("out.png"), "the user's earlier result");
  check({"stairs", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--json",
         s("out.png"), "--overlay", s("out.png")},
        {2, "error: --overlay and --json name the same file"});
  check({"obstacles", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--json",
         s("x.png"), "--overlay", s("x.png")},
        {2, "error: --overlay and --json name the same file"});
  check({"ground", "--rig", s("rig.yaml"), "--height", "1.6", "--pitch-deg", "28", "-o",
         s("out.json"), "--json", s("out.json")},
        {2, "error: -o and --json name the same file"});
  check({"rig", "--rig", s("rig.yaml"), "--json", "-"}, {0, ""});
}

TEST_F(Hostile, AnOutputOnAnInputIsAUsageErrorNamingBoth) {
  check({"stairs", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--json",
         s("rig.yaml")},
        {2, "error: --json would overwrite the input given to --rig"});
  check({"stairs", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--overlay",
         s("l.png")},
        {2, "error: --overlay would overwrite the input given to --left"});
  check({"obstacles", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"),
         "--overlay", s("r.png")},
        {2, "error: --overlay would overwrite the input given to --right"});
  check({"rig", "--rig", s("rig.yaml"), "--json", s("rig.yaml")},
        {2, "error: --json would overwrite the input given to --rig"});
  check({"ground", "--rig", s("rig.yaml"), "--height", "1.6", "--pitch-deg", "28", "-o",
         s("out.yaml"), "--json", s("rig.yaml")},
        {2, "error: --json would overwrite the input given to --rig"});
  put(p("moves.json"), "{}");
  check({"calibrate-arm", "--moves", s("moves.json"), "--json", s("moves.json")},
        {2, "error: --json would overwrite the input given to --moves"});
  put(p("scene.yaml"), "x");
  fs::create_directory(p("out"));
  fs::create_symlink("../scene.yaml", p("out/truth.json"));
  check({"sim", "render", "--scene", s("scene.yaml"), "--out", s("out")},
        {2, "error: --out would overwrite the input given to --scene"});
}

// Every command goes through the output layer: its outputs are checked before any work.
TEST_F(Hostile, EveryCommandChecksItsOutputsBeforeAnyWork) {
  fs::create_directory(p("adir"));
  const std::string dir = s("adir");
  const Expect is_dir{1, "error: is a directory, not a file: " + dir + " (--json)"};
  check({"rig", "--rig", s("rig.yaml"), "--json", dir}, is_dir);
  check({"stairs", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--json",
         dir},
        is_dir);
  check({"obstacles", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--json",
         dir},
        is_dir);
  check(
      {"ball", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--json", dir},
      is_dir);
  check({"ground", "--rig", s("rig.yaml"), "--height", "1.6", "--pitch-deg", "28", "-o",
         s("o.yaml"), "--json", dir},
        is_dir);
  check({"calibrate", "--board", "9x6", "--square", "0.025", "--left", s("l.png"), "--right",
         s("r.png"), "-o", s("o.yaml"), "--json", dir},
        is_dir);
  check({"calibrate-arm", "--moves", s("rig.yaml"), "--json", dir}, is_dir);
  check({"sim", "stairs", "--json", dir, "--no-results"}, is_dir);
  check({"sim", "grasp", "--json", dir, "--no-results"}, is_dir);
  check({"sim", "handeye", "--json", dir, "--no-results"}, is_dir);
  check({"sim", "stair-accuracy", "--json", dir, "--no-results"}, is_dir);
  check({"calibrate", "--board", "9x6", "--square", "0.025", "--left", s("l.png"), "--right",
         s("r.png"), "-o", s("o.yaml"), "--json", s("o.yaml")},
        {2, "error: -o and --json name the same file"});
  check({"ball", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"),
         "--overlay-dir", s("rig.yaml")},
        {1, "error: exists and is not a directory"});
  check({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(), "--out",
         s("rig.yaml")},
        {1, "error: exists and is not a directory"});
  check({"demo", "--out", s("rig.yaml")}, {1, "error: report directory exists and is not a"});
}

TEST_F(Hostile, GroundMayUpdateTheRigItReadsInPlace) {
  const auto r = run({"ground", "--rig", s("rig.yaml"), "--height", "1.2", "--pitch-deg", "20",
                      "-o", s("rig.yaml"), "--json", s("g.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rig = run({"rig", "--rig", s("rig.yaml")});
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  EXPECT_NEAR(nlohmann::json::parse(rig.out)["camera_height_m"].get<double>(), 1.2, 1e-12);
}

TEST_F(Hostile, WhatCanNeverBeWrittenFailsBeforeAnyWork) {
  fs::create_directory(p("adir"));
  check({"rig", "--rig", s("rig.yaml"), "--json", s("adir")}, {1, "error: is a directory"});
  check({"rig", "--rig", s("rig.yaml"), "--json", s("nodir/x.json")},
        {1, "error: output directory does not exist"});
  check({"stairs", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--overlay",
         s("o.txt")},
        {1, "error: cannot write an image with this extension"});
  // sim render: all four outputs or none, also when one of them is a directory.
  fs::create_directories(p("render/truth.json"));
  check({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(), "--out",
         s("render")},
        {1, "error: is a directory, not a file"});
}

// ---- 2. a full disk, a size limit ----

TEST_F(Hostile, AFileSizeLimitKeepsTheRigItWouldHaveReplaced) {
  const auto r = check({"ground", "--rig", s("rig.yaml"), "--height", "1.2", "--pitch-deg", "20",
                        "-o", s("rig.yaml")},
                       {1, "error: cannot write: File too large (" + s("rig.yaml") + ")"},
                       {.file_size_limit = 1024});
  EXPECT_EQ(slurp(p("rig.yaml")), rig_text());
}

TEST_F(Hostile, AFullDeviceIsAnErrorNotASuccess) {
  if (!make_device(p("fulldev"), 7)) GTEST_SKIP() << "mknod needs root";
  check({"rig", "--rig", s("rig.yaml"), "--json", s("fulldev")},
        {1, "error: cannot write: No space left on device (" + s("fulldev") + ")"});
}

// ---- 3. stdout ----

TEST_F(Hostile, AStdoutWriteErrorExitsOne) {
  if (!make_device(p("fulldev"), 7)) GTEST_SKIP() << "mknod needs root";
  check({"rig", "--rig", s("rig.yaml")},
        {1, "error: cannot write: No space left on device (standard output)"},
        {.stdout_path = p("fulldev")});
  check({"--help"}, {1, "error: cannot write to standard output"}, {.stdout_path = p("fulldev")});
}

// ---- 4. crashes ----

TEST_F(Hostile, DeeplyNestedFilesAreRefusedByEveryReader) {
  const std::string deep = "%YAML:1.0\nimage_width: " + std::string(50000, '[') + "\n";
  put(p("deep.yaml"), deep);
  const Expect nested{1, "error: nested more than 64 levels deep"};
  check({"rig", "--rig", s("deep.yaml")}, nested);
  check({"stairs", "--rig", s("deep.yaml"), "--left", s("l.png"), "--right", s("r.png")}, nested);
  check({"obstacles", "--rig", s("deep.yaml"), "--left", s("l.png"), "--right", s("r.png")},
        nested);
  check(
      {"ground", "--rig", s("deep.yaml"), "--height", "1", "--pitch-deg", "10", "-o", s("o.yaml")},
      nested);
  check({"ball", "--rig", s("deep.yaml"), "--left", s("l.png"), "--right", s("r.png")}, nested);
  check({"sim", "render", "--scene", s("deep.yaml"), "--out", s("out")}, nested);
  put(p("deep.json"), std::string(50000, '[') + std::string(50000, ']'));
  check({"calibrate-arm", "--moves", s("deep.json")}, nested);
}

// Each input a fuzzer once crashed or hung on (fuzz/README.md) is a clear error from the command
// that reads that kind of file, within the test's time limit.
TEST_F(Hostile, EveryFuzzFindingIsAClearErrorFromTheCommand) {
  const fs::path corpus = fs::path(SG_SOURCE_DIR) / "fuzz" / "corpus";
  int inputs = 0;
  for (const auto& [target, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"fuzz_rig_reader", {"rig", "--rig"}},
           {"fuzz_scene_reader", {"sim", "render", "--scene"}}})
    for (const auto& entry : fs::directory_iterator(corpus / target)) {
      if (entry.path().filename().string().rfind("regression-", 0) != 0) continue;
      fs::copy_file(entry.path(), p("finding.yaml"), fs::copy_options::overwrite_existing);
      std::vector<std::string> command = args;
      command.push_back(s("finding.yaml"));
      if (target == "fuzz_scene_reader") command.insert(command.end(), {"--out", s("out")});
      SCOPED_TRACE(entry.path().string());
      check(command, {1, "error: "});
      ++inputs;
    }
  EXPECT_GE(inputs, 3);
}

// ---- 5. silent wrong values ----

TEST_F(Hostile, RigValuesFileStorageWouldChangeAreRefused) {
  const auto refused = [&](const std::string& text, const std::string& starts) {
    put(p("bad.yaml"), text);
    check({"rig", "--rig", s("bad.yaml")}, {1, starts});
  };
  refused(rig_text("image_width: 640", "image_width: 4294967936"),
          "error: integer 4294967936 on line 3 is out of range");
  refused(rig_text("image_width: 640", "image_width: 0640"),
          "error: integer 0640 on line 3 has a leading zero");
  refused(rig_text("dt: d\n   data: [ 600.", "dt: u\n   data: [ 600."),
          "error: M1: value 600 (element 0) does not fit dt 'u'");
  refused(rig_text() + "image_width: 320\n", "error: key given twice");
}

TEST_F(Hostile, SceneValuesFileStorageWouldChangeAreRefused) {
  std::string scene =
      replaced(slurp(kScenes / "default_stairs.yaml"), "supersample: 2", "supersample: 4294967298");
  put(p("humanoid_head_rig.yaml"), slurp(kScenes / "humanoid_head_rig.yaml"));
  put(p("scene.yaml"), scene);
  check({"sim", "render", "--scene", s("scene.yaml"), "--out", s("out")},
        {1, "error: integer 4294967298 on line"});
  scene = replaced(slurp(kScenes / "default_stairs.yaml"), "position_m: [2.0, 0.0, 0.0]",
                   "position_m: [1e308, 0.0, 0.0]");
  put(p("scene.yaml"), scene);
  check({"sim", "render", "--scene", s("scene.yaml"), "--out", s("out")},
        {1, "error: must be within"});
}

TEST_F(Hostile, IntegerAndListOptionsAreParsedStrictly) {
  const Expect usage{2, "error: --seed: "};
  for (const std::string seed : {"-1", "18446744073709551616", "", "010", "0x10", "1e3"})
    check({"sim", "grasp", "--trials", "1", "--seed", seed, "--no-results"}, usage);
  check({"sim", "grasp", "--speed-mps", "0.1,,0.2", "--no-results"},
        {2, "error: empty item in the comma-separated list '0.1,,0.2' (--speed-mps)"});
  check({"sim", "handeye", "--focal-mm", "25,", "--no-results"},
        {2, "error: empty item in the comma-separated list"});
  check({"sim", "stairs", "--trials", "4294967297", "--no-results"},
        {2, "error: Could not convert: --trials = 4294967297"});
}

TEST_F(Hostile, NumbersOutsideWhatTheMethodsCanUseAreRefused) {
  for (const std::string noise : {"nan", "-1", "inf"})
    check({"calibrate-arm", "--hand-eye-study", "--trials", "2", "--rotation-noise-deg", noise},
          {2, "error: --rotation-noise-deg: "});
  check({"sim", "handeye", "--trials", "1", "--corners", "analytic", "--analytic-noise-px", "1e308",
         "--no-results"},
        {2, "error: --analytic-noise-px: "});
  check({"ball", "--rig", s("rig.yaml"), "--left", s("l.png"), "--right", s("r.png"), "--fps",
         "1e-308"},
        {2, "error: --fps: "});
}

// ---- 7. the smaller ones ----

TEST_F(Hostile, AnUnreadableFileSaysPermissionDenied) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to run as another user";
  ::chmod(p("rig.yaml").c_str(), 0600);
  ::chmod(dir_.path().c_str(), 0755);
  const auto r = run({"rig", "--rig", s("rig.yaml")}, {.uid = 65534});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(first_line(r.err), "error: cannot read: Permission denied (" + s("rig.yaml") + ")");
}

TEST_F(Hostile, ATooLargeChessboardIsRefusedBeforeItsTruthFillsTheDisk) {
  const std::string scene = replaced(
      replaced(slurp(kScenes / "chessboard.yaml"), "cols: 9", "cols: 200"), "rows: 6", "rows: 200");
  put(p("board.yaml"), scene);
  check({"sim", "render", "--scene", s("board.yaml"), "--out", s("out")},
        {1, "error: the chessboards have more than 20000 corners in all"});
}

TEST_F(Hostile, ImageGlobsHaveBracketClassesAndIgnoreASymlinkLoop) {
  fs::create_directory(p("seq"));
  fs::create_symlink("loop_b", p("seq/loop_a"));
  fs::create_symlink("loop_a", p("seq/loop_b"));
  put(p("seq/left1.png"), "x");
  put(p("seq/right1.png"), "x");
  // Bracket classes: the pattern matches (the failure is the images, not "no files match").
  check({"calibrate", "--board", "9x6", "--square", "0.025", "--left", s("seq/left[12].png"),
         "--right", s("seq/left[1].png"), "-o", s("o.yaml")},
        {1, "error: --left and --right name the same image"});
  check({"ball", "--rig", s("rig.yaml"), "--left", s("seq/left*.png"), "--right",
         s("seq/right*.png")},
        {1, "error: cannot decode image"});
}

}  // namespace
}  // namespace stereoguide::testing
