#pragma once
// Numbers as text: the one parser of the numbers vrths reads (configuration
// values, command-line counts, study files, run records, recorded CSVs,
// measured profiles, pole lists, unit factors) and the two formats it writes
// them in.
//
// Reading. A real is the whole text
//     [+-]? ( D+ [ . D* ] | . D+ ) ( [eE] [+-]? D+ )?        (D: 0-9)
// and nothing else: no white space (a caller whose format allows blanks
// around a field trims it first, as Config and the CSV readers do), no
// hexadecimal (0x1p3), no digit separators. It is converted correctly
// rounded and in the "C" locale whatever the process's (std::from_chars:
// a Python session with a German LC_NUMERIC reads 0.5 as 0.5). By default
// (RealRange::Finite) the value must be finite and a normal double or 0:
// inf, nan, 1e309 and 1e-320 (a subnormal; 1e-400 would read as 0) are
// refused. Data vrths recorded
// itself (a CSV of a diverged run, a decayed value) reads with
// RealRange::Recorded, which also takes [+-]?(nan|inf|infinity) in any case
// and any magnitude. An integer is [+-]? D+ within the range of a long.
//
// Writing, two named formats (which file takes which: docs/OUTPUTS.md):
//   formatExact  the shortest text that reads back as the same double
//                (std::to_chars), laid out as printf's %g lays out digits:
//                fixed for decimal exponents -4 <= x < max(6, digits), else
//                d.ddde<x> with a bare exponent (1e-5, 2.7e7, -1.5213e6),
//                for what must give back the very value.
//   formatTable  printf's "%.10g", byte for byte: ten digits lie beyond every
//                figure vrths quotes and keep the tables small; the CSV
//                stream writes millions of them, so it is a fast formatter of
//                its own (one multiplication by an exact power of ten in the
//                usual case), tested against printf.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vrths {

enum class RealRange {
    Finite,   ///< finite, a normal double or 0 (every value a user gives)
    Recorded  ///< also nan, inf and any magnitude (the records vrths writes)
};

/// The real `text` spells (the grammar above), or nothing.
std::optional<double> readReal(std::string_view text, RealRange range = RealRange::Finite);
/// The integer `text` spells ([+-]?D+ within a long), or nothing.
std::optional<long> readInteger(std::string_view text);

/// readReal or ConfigError(key, text, reason) with reason "expected a
/// number", "must be finite" (inf, nan) or "out of range" (beyond
/// 1.8e308, or not 0 and below 2.2e-308).
double parseReal(const std::string& key, const std::string& text);
/// readInteger or ConfigError(key, text, "expected an integer").
long parseInteger(const std::string& key, const std::string& text);
/// An integer from min to max, or ConfigError(key, text, "expected an
/// integer from MIN to MAX").
long parseInteger(const std::string& key, const std::string& text, long min, long max);
/// Comma-separated reals (elements trimmed; "" is the empty list); an empty
/// element or a bad one throws ConfigError(key, text, ..).
std::vector<double> parseRealList(const std::string& key, const std::string& text);

/// v spelled exactly (the shortest text strtod reads back as v; see above).
std::string formatExact(double v);
/// The elements of v by formatExact, comma-separated.
std::string formatExact(const std::vector<double>& v);
/// v as printf's "%.10g".
std::string formatTable(double v);
/// The same at out, which must have room for kMaxFormattedDouble chars;
/// returns the end (bytes after it, within that room, may hold scratch).
/// Values whose digits lie within 1e-4 of a rounding tie, subnormals,
/// |v| > 1e31 or < 1e-35, infinities and NaN go to std::to_chars(general, 10).
char* formatTable(char* out, double v);
constexpr size_t kMaxFormattedDouble = 32;

/// v rounded to `digits` significant decimal digits (1..17), correctly:
/// the double nearest to that decimal. A study's range a + i*step is
/// rounded to 12 digits, so 0.1 + 2*0.1 gives the case value 0.3.
double roundSignificant(double v, int digits);

}  // namespace vrths
