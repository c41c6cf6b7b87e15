#include "stereoguide/core/file_glob.hpp"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/natural_order.hpp"

namespace stereoguide {

bool has_wildcard(const std::string& text) {
  return text.find_first_of("*?[") != std::string::npos;
}

std::vector<std::filesystem::path> match_files(const std::string& pattern,
                                               const std::string& where) {
  glob_t found{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &found);
  struct Free {
    glob_t* g;
    ~Free() { ::globfree(g); }
  } free_found{&found};
  if (rc == GLOB_ABORTED) throw Error("cannot read a directory of '" + pattern + "'", where);
  if (rc == GLOB_NOSPACE) throw Error("out of memory matching '" + pattern + "'", where);
  std::vector<std::filesystem::path> out;
  if (rc == 0) {
    for (std::size_t i = 0; i < found.gl_pathc; ++i) {
      struct stat st {};
      if (::stat(found.gl_pathv[i], &st) == 0 && S_ISREG(st.st_mode))
        out.emplace_back(found.gl_pathv[i]);
    }
  }
  if (out.empty()) throw Error("no files match '" + pattern + "'", where);
  std::sort(out.begin(), out.end(),
            [](const std::filesystem::path& a, const std::filesystem::path& b) {
              return natural_less(a.string(), b.string());
            });
  return out;
}

}  // namespace stereoguide
