#pragma once
// The one helper the unit tests use to check a refusal's message (shared by every test folder).

#include <stdexcept>
#include <string>

namespace heliwake::test {

/// The std::invalid_argument message of f(), or "(no error)" if it does not throw (any other
/// exception propagates, so a wrong exception type fails the test).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace heliwake::test
