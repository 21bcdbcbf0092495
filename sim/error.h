// The three checks of tudp-bench (STYLE.md, after Drake):
//  - TUDP_ASSERT(cond): a developer assumption, checked in debug builds only.
//  - TUDP_DEMAND(cond, msg): an invariant that must hold in every build; aborts with file and line.
//  - throw InputError(...): bad user input (a file, a flag, a config, an action). Library code throws
//    and never catches; `main` and tests catch, print the message and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace tudp {

// Bad user input: the message names the input and says what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] void demand_failed(const char* condition, const char* file, int line,
                                const std::string& message);
}  // namespace detail

}  // namespace tudp

#define TUDP_DEMAND(cond, message)                                                  \
  do {                                                                              \
    if (!(cond)) ::tudp::detail::demand_failed(#cond, __FILE__, __LINE__, message); \
  } while (false)

#ifdef NDEBUG
#define TUDP_ASSERT(cond) \
  do {                    \
  } while (false)
#else
#define TUDP_ASSERT(cond) TUDP_DEMAND(cond, "assertion failed")
#endif
