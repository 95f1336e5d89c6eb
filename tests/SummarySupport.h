#pragma once
// The figures of a command's one-line summary as the tests expect them
// printed from metrics.json (tests/test_summaries.cpp, tests/test_link.cpp,
// tests/test_docs_readme.cpp): written here from the summaries' documented
// formats (apps/cli/RunSupport.h), not with the CLI's own formatter.

#include <cmath>
#include <cstdio>
#include <string>

namespace vrths::test {

/// v with `decimals` decimals ("%.*f").
inline std::string fixedDigits(double v, int decimals) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, v);
    return text;
}

/// Three significant digits in fixed notation: 2.63, 0.0447, 35.4, 180.
inline std::string threeSignificant(double v) {
    if (v == 0) return "0";
    int decimals = 2;
    for (double a = std::abs(v); a >= 10 && decimals > 0; a /= 10) --decimals;
    for (double a = std::abs(v); a < 1 && decimals < 12; a *= 10) ++decimals;
    return fixedDigits(v, decimals);
}

}  // namespace vrths::test
