// One error type for the whole project (GDAL/samtools style): every tool prints
// "tool: message" and maps the category to a documented exit code (docs/tools.md).
#pragma once
#include <stdexcept>
#include <string>

namespace shearagg {

enum class ErrorKind {
  Usage = 2,      // bad command line
  Input = 3,      // unreadable/invalid input file (names the file and the item)
  Config = 4,     // invalid configuration (names the key)
  Numerical = 5,  // NaN/Inf, runaway overlap, step-size collapse: the run stops
  Mismatch = 6,   // inputs that do not belong together (encounter vs event, ...)
  Io = 7,         // cannot write output
  Internal = 10,  // a bug: an invariant that should never fail
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& msg) : std::runtime_error(msg), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  int exit_code() const noexcept { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

[[noreturn]] inline void fail(ErrorKind kind, const std::string& msg) { throw Error(kind, msg); }

// Internal invariant check that stays on in Release builds.
#define SHEARAGG_CHECK(cond, msg)                                                      \
  do {                                                                                 \
    if (!(cond))                                                                       \
      ::shearagg::fail(::shearagg::ErrorKind::Internal,                                \
                       std::string("internal check failed: ") + #cond + ": " + (msg)); \
  } while (0)

}  // namespace shearagg
