// The output layer (core/output_files.hpp): what each kind of path becomes, collisions, checked
// writes, and that a failure leaves every existing file as it was.
#include "stereoguide/core/output_files.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <thread>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/usage_error.hpp"
#include "support/test_support.hpp"

namespace stereoguide {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Names in the directory, so a test can see that no temporary was left behind.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::lstat(p.c_str(), &st), 0);
  return st.st_mode;
}

// A private character device node like /dev/null (1, 3) or /dev/full (1, 7), never the machine's.
bool make_char_device(const fs::path& p, unsigned minor) {
  return ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OutputFiles, ANewFileAppearsOnlyAtCommitWithTheUmasksMode) {
  ScratchDir dir;
  const fs::path target = dir / "out.json";
  const mode_t mask = ::umask(022);
  {
    OutputFiles outputs;
    Output& out = outputs.add(target.string(), "--json");
    out.write("{\"a\": ");
    out.write("1}\n");
    EXPECT_FALSE(fs::exists(target));  // staged, not yet visible
    outputs.commit();
  }
  ::umask(mask);
  EXPECT_EQ(slurp(target), "{\"a\": 1}\n");
  EXPECT_EQ(mode_of(target) & 0777, 0644u);
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"out.json"});
}

TEST(OutputFiles, AReplacedFileKeepsItsModeAndItsOldContentUntilCommit) {
  ScratchDir dir;
  const fs::path target = dir / "rig.yaml";
  put(target, "old");
  ::chmod(target.c_str(), 0640);
  OutputFiles outputs;
  outputs.add(target.string(), "-o").write("new");
  EXPECT_EQ(slurp(target), "old");
  outputs.commit();
  EXPECT_EQ(slurp(target), "new");
  EXPECT_EQ(mode_of(target) & 07777, 0640u);
}

TEST(OutputFiles, AFailedCommandLeavesTheOldFileAndNoTemporary) {
  ScratchDir dir;
  const fs::path target = dir / "rig.yaml";
  put(target, "old content");
  try {
    OutputFiles outputs;
    outputs.add(target.string(), "-o").write("half a ri");
    throw Error("the work failed");
  } catch (const Error&) {
  }
  EXPECT_EQ(slurp(target), "old content");
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"rig.yaml"});
}

TEST(OutputFiles, AnOutputNeverWrittenIsLeftAlone) {
  ScratchDir dir;
  put(dir / "a.json", "keep");
  OutputFiles outputs;
  outputs.add((dir / "a.json").string(), "--json");
  outputs.commit();
  EXPECT_EQ(slurp(dir / "a.json"), "keep");
}

TEST(OutputFiles, ASymlinksTargetIsWrittenAndTheLinkKept) {
  ScratchDir dir;
  fs::create_directory(dir / "real");
  put(dir / "real" / "data.json", "old");
  fs::create_symlink("real/data.json", dir / "link.json");
  fs::create_symlink("real/new.json", dir / "dangling.json");
  OutputFiles outputs;
  outputs.add((dir / "link.json").string(), "--json").write("new");
  outputs.add((dir / "dangling.json").string(), "--other").write("created");
  outputs.commit();
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.json"));
  EXPECT_EQ(slurp(dir / "real" / "data.json"), "new");
  EXPECT_EQ(slurp(dir / "real" / "new.json"), "created");
}

TEST(OutputFiles, ASymlinkLoopIsRefused) {
  ScratchDir dir;
  fs::create_symlink("b", dir / "a");
  fs::create_symlink("a", dir / "b");
  EXPECT_NE(error_of([&] {
              classify_output_path((dir / "a").string(), "--json");
            }).find("symbolic links"),
            std::string::npos);
}

TEST(OutputFiles, ACharacterDeviceIsWrittenInPlaceAndStaysADevice) {
  ScratchDir dir;
  const fs::path null = dir / "nulldev";
  if (!make_char_device(null, 3)) GTEST_SKIP() << "mknod needs root";
  EXPECT_EQ(classify_output_path(null.string()).kind, OutputPathKind::character_device);
  {
    OutputFiles outputs;
    outputs.add(null.string(), "--json").write("discarded");
    // Two outputs on /dev/null lose nothing.
    outputs.add(null.string(), "--overlay", {.format = OutputFormat::image})
        .write_image(cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
    outputs.commit();
  }
  EXPECT_TRUE(S_ISCHR(mode_of(null)));
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"nulldev"});
}

TEST(OutputFiles, AFullDeviceIsAnErrorWithTheOsReason) {
  ScratchDir dir;
  const fs::path full = dir / "fulldev";
  if (!make_char_device(full, 7)) GTEST_SKIP() << "mknod needs root";
  OutputFiles outputs;
  Output& out = outputs.add(full.string(), "--json");
  const std::string what = error_of([&] { out.write("x"); });
  EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
  EXPECT_NE(what.find(full.string()), std::string::npos) << what;
}

TEST(OutputFiles, AFifoIsWrittenInPlace) {
  ScratchDir dir;
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  {
    OutputFiles outputs;
    Output& out = outputs.add(fifo.string(), "--json");
    EXPECT_TRUE(out.path().is_stream());
    out.write("line 1\n");
    out.write("line 2\n");
    outputs.commit();
  }
  reader.join();
  EXPECT_EQ(received, "line 1\nline 2\n");
  EXPECT_TRUE(S_ISFIFO(mode_of(fifo)));
}

TEST(OutputFiles, DashAndDevStdoutAreTheStandardOutputDescriptor) {
  for (const std::string path : {"-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
    const OutputPath p = classify_output_path(path);
    EXPECT_EQ(p.kind, OutputPathKind::descriptor) << path;
    EXPECT_EQ(p.descriptor, 1) << path;
  }
  EXPECT_EQ(classify_output_path("/dev/stderr").descriptor, 2);
  EXPECT_NE(error_of([] { classify_output_path("/dev/fd/987", "--json"); }).find("not open"),
            std::string::npos);
}

TEST(OutputFiles, WhatCanNeverBeWrittenIsRefusedWhenAdded) {
  ScratchDir dir;
  fs::create_directory(dir / "sub");
  const auto refused = [&](const std::string& path, const std::string& words) {
    OutputFiles outputs;
    const std::string what = error_of([&] { outputs.add(path, "--json"); });
    EXPECT_NE(what.find(words), std::string::npos) << path << ": " << what;
    EXPECT_NE(what.find("--json"), std::string::npos) << what;
  };
  refused("", "empty");
  refused((dir / "sub").string(), "is a directory");
  refused((dir / "sub").string() + "/", "directory");
  refused((dir / "missing" / "x.json").string(), "output directory does not exist");
  put(dir / "file", "x");
  refused((dir / "file" / "x.json").string(), "not a directory");
  if (::mknod((dir / "disk").c_str(), S_IFBLK | 0600, makedev(7, 0)) == 0)
    refused((dir / "disk").string(), "block device");
  OutputFiles outputs;
  const std::string what = error_of(
      [&] { outputs.add((dir / "x.txt").string(), "--overlay", {.format = OutputFormat::image}); });
  EXPECT_NE(what.find("extension"), std::string::npos) << what;
}

TEST(OutputFiles, TwoOutputsOnOneFileAreAUsageErrorNamingBoth) {
  ScratchDir dir;
  put(dir / "real.json", "keep");
  fs::create_symlink("real.json", dir / "alias.json");
  const auto collide = [&](const std::string& a, const std::string& b) {
    OutputFiles outputs;
    outputs.add(a, "--json");
    try {
      outputs.add(b, "--overlay");
      ADD_FAILURE() << a << " vs " << b << ": no error";
    } catch (const UsageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--json"), std::string::npos) << what;
      EXPECT_NE(what.find("--overlay"), std::string::npos) << what;
    }
  };
  collide((dir / "real.json").string(), (dir / "real.json").string());
  collide((dir / "real.json").string(), (dir / "alias.json").string());
  collide((dir / "new.json").string(), (dir / "." / "new.json").string());
  collide("-", "/dev/stdout");
  EXPECT_EQ(slurp(dir / "real.json"), "keep");
}

TEST(OutputFiles, AnOutputOnAnInputIsAUsageErrorUnlessDeclaredAReplacement) {
  ScratchDir dir;
  put(dir / "rig.yaml", "rig");
  fs::create_symlink("rig.yaml", dir / "link.yaml");
  {
    OutputFiles outputs;
    outputs.add_input(dir / "rig.yaml", "--rig");
    try {
      outputs.add((dir / "link.yaml").string(), "--json");
      ADD_FAILURE() << "no error";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--rig/--json"), std::string::npos) << e.what();
    }
  }
  {  // the input declared after the output is checked too
    OutputFiles outputs;
    outputs.add((dir / "rig.yaml").string(), "--overlay");
    EXPECT_THROW(outputs.add_input(dir / "rig.yaml", "--left"), UsageError);
  }
  {
    OutputFiles outputs;
    outputs.add_input(dir / "rig.yaml", "--rig");
    outputs.add((dir / "rig.yaml").string(), "-o", {.may_replace_input = "--rig"}).write("new");
    outputs.commit();
  }
  EXPECT_EQ(slurp(dir / "rig.yaml"), "new");
}

TEST(OutputFiles, AllFilesAppearTogetherOrNone) {
  ScratchDir dir;
  put(dir / "a.json", "old a");
  {
    OutputFiles outputs;
    outputs.add((dir / "a.json").string(), "--a").write("new a");
    outputs.add((dir / "b.json").string(), "--b").write("new b");
    // A failure between the writes and the commit: neither file changes.
  }
  EXPECT_EQ(slurp(dir / "a.json"), "old a");
  EXPECT_FALSE(fs::exists(dir / "b.json"));
  {
    OutputFiles outputs;
    outputs.add((dir / "a.json").string(), "--a").write("new a");
    outputs.add((dir / "b.json").string(), "--b").write("new b");
    outputs.commit();
  }
  EXPECT_EQ(slurp(dir / "a.json"), "new a");
  EXPECT_EQ(slurp(dir / "b.json"), "new b");
}

TEST(OutputFiles, ADirectoryItCreatedIsRemovedOnFailureAndAnExistingOneKept) {
  ScratchDir dir;
  {
    OutputFiles outputs;
    outputs.add_directory(dir / "new" / "deeper", "--out");
    EXPECT_TRUE(fs::is_directory(dir / "new" / "deeper"));
    outputs.add((dir / "new" / "deeper" / "x.png").string(), "--out").write("x");
  }
  EXPECT_FALSE(fs::exists(dir / "new"));
  fs::create_directory(dir / "existing");
  {
    OutputFiles outputs;
    outputs.add_directory(dir / "existing", "--out");
  }
  EXPECT_TRUE(fs::is_directory(dir / "existing"));
  put(dir / "plain", "x");
  OutputFiles outputs;
  EXPECT_NE(
      error_of([&] { outputs.add_directory(dir / "plain", "--out"); }).find("not a directory"),
      std::string::npos);
}

// A file-size limit (ulimit -f) stands in for a full disk: the write fails, the old file stays
// whole, no temporary is left. Run in a child so the limit does not reach the test process.
TEST(OutputFiles, AWriteBeyondTheFileSizeLimitKeepsTheOldFile) {
  ScratchDir dir;
  const fs::path target = dir / "rig.yaml";
  put(target, "the user's rig");
  const fs::path message = dir / "message";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1024, 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::string what = "(no error)";
    try {
      write_file(target, std::string(4096, 'x'));
    } catch (const Error& e) {
      what = e.what();
    }
    const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &unlimited);
    put(message, what);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(slurp(message).find("File too large (" + target.string() + ")"), std::string::npos)
      << slurp(message);
  EXPECT_EQ(slurp(target), "the user's rig");
  EXPECT_EQ(listing(dir.path()), (std::vector<std::string>{"message", "rig.yaml"}));
}

TEST(OutputFiles, ImagesAreEncodedByTheirExtension) {
  ScratchDir dir;
  const cv::Mat image(8, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  write_image_file(dir / "a.png", image);
  write_image_file(dir / "b.JPG", image);
  const cv::Mat png = cv::imread((dir / "a.png").string());
  ASSERT_EQ(png.size(), image.size());
  EXPECT_EQ(cv::norm(png, image, cv::NORM_INF), 0);
  EXPECT_EQ(slurp(dir / "b.JPG").substr(0, 2), "\xff\xd8");  // a JPEG, chosen by extension
}

}  // namespace
}  // namespace stereoguide
