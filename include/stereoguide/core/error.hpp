#pragma once
// Errors in tiers (STYLE.md §6):
//  - a broken precondition is a programming error: SG_EXPECTS aborts, in every build type;
//  - an expected failure (no stair in view, no convergence) is a value: std::optional or a result
//    that carries its reason, never a sentinel;
//  - malformed files and arguments throw stereoguide::Error naming what failed and where; the CLI
//    catches it once and prints `error: <what> (<where>)`.
#include <stdexcept>
#include <string>

namespace stereoguide {

class Error : public std::runtime_error {
 public:
  // `what`: the problem in words; `where`: file and key, frame or argument ("rig.yaml:M1").
  explicit Error(const std::string& what, const std::string& where = {});

  const std::string& problem() const { return problem_; }
  const std::string& where() const { return where_; }

 private:
  std::string problem_;
  std::string where_;
};

namespace detail {
[[noreturn]] void precondition_failed(const char* condition, const char* file, int line);
}  // namespace detail

}  // namespace stereoguide

#define SG_EXPECTS(cond)         \
  ((cond) ? static_cast<void>(0) \
          : ::stereoguide::detail::precondition_failed(#cond, __FILE__, __LINE__))
