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
  /// `of_the_input` false: the failure lies in how the work ran (a reader process crashed,
  /// hung or ran out of memory), so running it again may give another outcome.
  explicit Error(const std::string& what, bool of_the_input = true)
      : std::runtime_error(what), of_the_input_(of_the_input) {}

  /// True when the same input and options fail the same way every time.
  bool of_the_input() const { return of_the_input_; }

 private:
  bool of_the_input_;
};

}  // namespace blankflat
