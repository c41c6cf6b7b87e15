#pragma once
// Image sequences named by a shell pattern (`--left 'left[01]*.jpg'`): POSIX glob(3), so `*`, `?`
// and bracket classes work in every path component, as in the shell; cv::glob knows no classes
// and a directory walk stumbles on an unrelated symlink loop.
#include <filesystem>
#include <string>
#include <vector>

namespace stereoguide {

// The regular files matching `pattern` (symlinks to regular files included; directories, broken
// or looping symlinks that match are skipped), in natural order of their paths (l_2 before l_10,
// core/natural_order.hpp). Throws Error (where: `where`) when nothing matches or a directory
// cannot be read.
std::vector<std::filesystem::path> match_files(const std::string& pattern,
                                               const std::string& where);

// True when `text` holds a glob wildcard (`*`, `?` or `[`).
bool has_wildcard(const std::string& text);

}  // namespace stereoguide
