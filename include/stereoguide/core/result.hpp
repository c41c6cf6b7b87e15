#pragma once
// An expected failure is a value (STYLE.md §6, DESIGN.md "Errors"): a function that can fail for
// a reason its caller must handle (no stair in view, a filter that does not converge, an empty
// sample) returns Result<T>, which holds either the value or a Failure with a reason the caller
// can branch on and a message for people. No out-parameters for failures, no sentinels.
//
// Malformed files and arguments are not expected failures: they throw stereoguide::Error.
//
//   Result<Plane> fit = fit_plane(points);
//   if (!fit) return Failure{fit.reason(), "floor: " + fit.message()};
//   use(fit.value());
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

// Coarse reasons shared by every module. A module whose callers need finer reasons passes its own
// enum class as Result's second parameter.
enum class FailureKind {
  not_found,      // what was looked for is not in the data (no stair, no board)
  not_converged,  // an iteration stopped without meeting its criterion
  degenerate,     // the data are too few or too ill-conditioned to determine the answer
  out_of_view,    // a point behind the camera or outside the image
  empty_sample,   // a statistic of no values
  rejected,       // a plausibility check refused the result
};

const char* to_string(FailureKind kind);

template <class Reason = FailureKind>
struct Failure {
  Reason reason{};
  std::string message;  // what was missing or which check refused, in words
};

template <class Reason>
Failure(Reason, std::string) -> Failure<Reason>;

template <class T, class Reason = FailureKind>
class [[nodiscard]] Result {
 public:
  using value_type = T;
  using reason_type = Reason;

  Result(T value)
      : state_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit by design
  Result(Failure<Reason> failure)                            // NOLINT: implicit by design
      : state_(std::in_place_index<1>, std::move(failure)) {}

  bool ok() const noexcept { return state_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  // Precondition: ok(). Reading the value of a failure is a programming error.
  const T& value() const& {
    SG_EXPECTS(ok());
    return std::get<0>(state_);
  }
  T& value() & {
    SG_EXPECTS(ok());
    return std::get<0>(state_);
  }
  T&& value() && {
    SG_EXPECTS(ok());
    return std::get<0>(std::move(state_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  template <class U>
  T value_or(U&& fallback) const& {
    return ok() ? std::get<0>(state_) : static_cast<T>(std::forward<U>(fallback));
  }
  std::optional<T> to_optional() const& {
    return ok() ? std::optional<T>(std::get<0>(state_)) : std::nullopt;
  }

  // Precondition: !ok().
  const Failure<Reason>& failure() const {
    SG_EXPECTS(!ok());
    return std::get<1>(state_);
  }
  Reason reason() const { return failure().reason; }
  const std::string& message() const { return failure().message; }

 private:
  std::variant<T, Failure<Reason>> state_;
};

}  // namespace stereoguide
