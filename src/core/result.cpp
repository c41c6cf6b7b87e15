#include "stereoguide/core/result.hpp"

namespace stereoguide {

const char* to_string(FailureKind kind) {
  switch (kind) {
    case FailureKind::not_found:
      return "not found";
    case FailureKind::not_converged:
      return "not converged";
    case FailureKind::degenerate:
      return "degenerate";
    case FailureKind::out_of_view:
      return "out of view";
    case FailureKind::empty_sample:
      return "empty sample";
    case FailureKind::rejected:
      return "rejected";
  }
  return "unknown";
}

}  // namespace stereoguide
