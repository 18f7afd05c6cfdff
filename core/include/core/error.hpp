#pragma once
// The one exception type for errors a user can cause, with the kind of refusal it is.

#include <stdexcept>
#include <string>
#include <string_view>

namespace blankflat {

/// What kind of refusal an Error is, so that a batch can be sorted by cause (the report,
/// summary.json and summary.csv carry it by code_name()).
enum class ErrorCode {
  other,           ///< none of those below
  bad_option,      ///< an option value malformed or out of range
  unreadable,      ///< a missing, empty or unreadable file, or a format blankflat does not read
  damaged_file,    ///< a STEP, IGES or mesh file whose content is broken
  not_a_sheet,     ///< a solid that is not a sheet of constant thickness
  closed_surface,  ///< a sheet without a boundary, or with handles: it needs a cut to open flat
  bad_mesh,        ///< a mesh with no usable triangles, or one no repair makes a sheet of
  folded,          ///< a surface or a flat layout that folds over itself
  not_credible,    ///< a flat pattern strained beyond --max-strain
  write_failed,    ///< an output that could not be written
  too_large,       ///< more triangles than --max-triangles allows
  timeout,         ///< the work took longer than its limit
  out_of_memory,   ///< the work ran out of memory
  interrupted,     ///< stopped by the user (Ctrl-C, SIGINT or SIGTERM)
  crashed,  ///< the process doing the work crashed or stopped without a result; the last code
};

/// The code as the outputs write it: "not-a-sheet", "out-of-memory", ...
std::string_view code_name(ErrorCode code);

/// Thrown for every error a user can cause: a missing or malformed file, a mesh or part that
/// cannot be flattened, an option out of range. what() is one line that says what is wrong
/// and what to do about it; callers print it as is. Programming errors stay std::logic_error.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what, ErrorCode code = ErrorCode::other)
      : std::runtime_error(what), code_(code) {}

  ErrorCode code() const { return code_; }

  /// True when the same input and options fail the same way every time: false for a timeout,
  /// running out of memory or a crash, where running it again may give another outcome.
  bool of_the_input() const {
    return code_ != ErrorCode::timeout && code_ != ErrorCode::out_of_memory &&
           code_ != ErrorCode::interrupted && code_ != ErrorCode::crashed;
  }

 private:
  ErrorCode code_;
};

inline std::string_view code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::other:
      return "other";
    case ErrorCode::bad_option:
      return "bad-option";
    case ErrorCode::unreadable:
      return "unreadable";
    case ErrorCode::damaged_file:
      return "damaged-file";
    case ErrorCode::not_a_sheet:
      return "not-a-sheet";
    case ErrorCode::closed_surface:
      return "closed-surface";
    case ErrorCode::bad_mesh:
      return "bad-mesh";
    case ErrorCode::folded:
      return "folded";
    case ErrorCode::not_credible:
      return "not-credible";
    case ErrorCode::write_failed:
      return "write-failed";
    case ErrorCode::too_large:
      return "too-large";
    case ErrorCode::timeout:
      return "timeout";
    case ErrorCode::out_of_memory:
      return "out-of-memory";
    case ErrorCode::interrupted:
      return "interrupted";
    case ErrorCode::crashed:
      return "crashed";
  }
  return "other";
}

}  // namespace blankflat
