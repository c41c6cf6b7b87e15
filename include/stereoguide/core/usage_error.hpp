#pragma once
// Arguments that contradict each other (two outputs on one file, an output on an input, a value
// outside what a method can use): the CLI prints it like an Error, `error: <what> (<where>)`, and
// exits 2 as for any other usage error.
#include "stereoguide/core/error.hpp"

namespace stereoguide {

class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace stereoguide
