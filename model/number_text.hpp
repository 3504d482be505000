#pragma once
// The one number formatter of heliwake's text: messages (model::format_value) and every file
// (reports::format_number, reports::dump_json) write a double the same way.

#include <string>

namespace heliwake::model {

/// Shortest decimal text that reads back to the same double (std::to_chars: "0.1", "-0",
/// "1e-05", at most 17 significant digits); non-finite values as "inf", "-inf" and "nan" (any
/// NaN, whatever its sign bit).
std::string format_value(double v);

}  // namespace heliwake::model
