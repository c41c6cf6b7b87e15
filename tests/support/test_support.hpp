#pragma once
// Helpers shared by the test executables: where the test data is, a scratch directory, and a way
// to run the built CLI and capture what it prints.
#include <filesystem>
#include <string>
#include <vector>

namespace stereoguide::testing {

// tests/data/<relative>; the data is in the repository (tests/data/README.md says where from).
std::filesystem::path data_path(const std::string& relative);

// A fresh empty directory under the system temp dir, removed when the object goes away.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs build/bin/stereoguide with `args` (no shell quoting needed) and captures both streams;
// in directory `cwd` when given (as a user outside the repository would).
CliResult run_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd = {});
// The same with `extra` appended to `base` (a command's fixed arguments plus one case's).
inline CliResult run_cli_with(std::vector<std::string> base,
                              const std::vector<std::string>& extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return run_cli(base);
}

}  // namespace stereoguide::testing
