#pragma once
// The one exception type for errors a user can cause.

#include <stdexcept>
#include <string>

namespace blankflat {

/// Thrown for every error a user can cause: a missing or malformed file, a mesh or part that
/// cannot be flattened, an option out of range. what() is one line that says what is wrong
/// and what to do about it; callers print it as is. Programming errors stay std::logic_error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace blankflat
