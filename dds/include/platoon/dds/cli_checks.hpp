#pragma once
// CLI11 checks for the numeric flags of every process. CLI11's own
// PositiveNumber / NonNegativeNumber / Range let NaN through (every
// comparison with NaN is false), and "inf" converts to a double, so a flag
// like --timeout nan used to reach the code. These refuse any value that is
// not a finite number, with a message naming the flag (exit code 2 through
// parse_cli).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace platoon::dds {

// A finite number in [low, high]; `what` describes the range in the message.
inline CLI::Validator finite_number(double low = -std::numeric_limits<double>::max(),
                                    double high = std::numeric_limits<double>::max(),
                                    const std::string& what = "a finite number") {
  return CLI::Validator(
      [low, high, what](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(x) || x < low || x > high)
          return text + " is not " + what;
        return {};
      },
      "FINITE");
}

inline CLI::Validator finite_positive() {
  return finite_number(std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                       "a finite number > 0");
}

inline CLI::Validator finite_non_negative() {
  return finite_number(0.0, std::numeric_limits<double>::max(), "a finite number >= 0");
}

}  // namespace platoon::dds
