#pragma once
// Doubles as text for the files Mix-ME writes (metrics.csv, config.yaml, messages).

#include <string>

namespace mixme {

// The shortest decimal text that reads back as exactly v (std::to_chars): 0.1 -> "0.1",
// 1 -> "1", 1e-300 -> "1e-300"; infinities and NaN as to_chars writes them ("inf", "nan").
std::string shortest_text(double v);

}  // namespace mixme
