// Two kinds of error (README.md, "Errors"):
//  - UserError: bad input (scene file, command line, a peer's message). Always on; the text says
//    what was wrong and how to fix it. NumericalBreakdown is the user-visible stop of a run whose
//    numbers broke down (negative Jacobian, singular moment matrix, NaN): it names the cause,
//    the process and the increment, and is never turned into a wrong answer.
//  - FLEXDIE_ASSERT: an internal invariant. Also always on (it is cheap), it throws
//    InternalError with file:line so that every main can print it and return non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace flexdie {

class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class NumericalBreakdown : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void failInvariant(const char* condition, const char* file, int line,
                                const std::string& message);

}  // namespace flexdie

#define FLEXDIE_ASSERT(condition, message)                                                 \
  do {                                                                                     \
    if (!(condition)) ::flexdie::failInvariant(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
