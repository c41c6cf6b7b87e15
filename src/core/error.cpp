#include "stereoguide/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace stereoguide {

namespace {
std::string compose(const std::string& what, const std::string& where) {
  return where.empty() ? what : what + " (" + where + ")";
}
}  // namespace

Error::Error(const std::string& what, const std::string& where)
    : std::runtime_error(compose(what, where)), problem_(what), where_(where) {}

namespace detail {
void precondition_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "stereoguide: precondition failed: %s at %s:%d\n", condition, file, line);
  std::abort();
}
}  // namespace detail

}  // namespace stereoguide
