#include "Numbers.h"

#include <locale.h>

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "Config.h"
#include "Text.h"

namespace vrths {

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// True when t (lower case compared) is one of the words of a non-finite
/// number: nan, inf, infinity.
bool nonFiniteWord(std::string_view t) {
    if (t.size() != 3 && t.size() != 8) return false;
    std::string w;
    for (char c : t) w += char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    return w == "nan" || w == "inf" || w == "infinity";
}

/// Whether text is [+-]?(D+[.D*]|.D+)([eE][+-]?D+)? as a whole.
bool decimalSyntax(std::string_view t) {
    const size_t n = t.size();
    size_t i = (n > 0 && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
    size_t digits = 0;
    while (i < n && isDigit(t[i])) ++i, ++digits;
    if (i < n && t[i] == '.') {
        ++i;
        while (i < n && isDigit(t[i])) ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < n && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
        size_t exponent = 0;
        while (i < n && isDigit(t[i])) ++i, ++exponent;
        if (exponent == 0) return false;
    }
    return i == n;
}

enum class RealRead { Ok, NotANumber, NonFinite, OutOfRange };

RealRead readRealInto(std::string_view t, RealRange range, double& v) {
    if (!decimalSyntax(t)) {
        const std::string_view word = t.substr(t.empty() || (t[0] != '+' && t[0] != '-') ? 0 : 1);
        if (!nonFiniteWord(word)) return RealRead::NotANumber;
        if (range == RealRange::Finite) return RealRead::NonFinite;
        const bool negative = t[0] == '-';
        v = word[0] == 'n' || word[0] == 'N' ? std::nan("") : HUGE_VAL;
        if (negative) v = -v;
        return RealRead::Ok;
    }
    // from_chars takes no '+'; a '-' it reads itself.
    const char* begin = t.data() + (t[0] == '+' ? 1 : 0);
    const char* end = t.data() + t.size();
    double x = 0;
    const auto r = std::from_chars(begin, end, x, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range) {
        if (range == RealRange::Finite) return RealRead::OutOfRange;
        // Beyond the doubles: strtod's inf above them, 0 below (in the "C"
        // locale, whatever the process's).
        static const locale_t c = newlocale(LC_ALL_MASK, "C", locale_t(0));
        x = strtod_l(std::string(begin, end).c_str(), nullptr, c);
    } else if (r.ec != std::errc() || r.ptr != end) {
        return RealRead::NotANumber;  // cannot happen after decimalSyntax; kept as the net
    }
    if (range == RealRange::Finite && x != 0 && std::fabs(x) < DBL_MIN) return RealRead::OutOfRange;
    v = x;
    return RealRead::Ok;
}

// Exact powers of ten: 10^k is a double without rounding for k <= 22.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

inline void twoDigits(char* d, uint32_t v) { std::memcpy(d, kDigitPairs + 2 * v, 2); }

/// The 10 decimal digits of q, 1e9 <= q < 1e10.
inline void tenDigits(char* d, uint64_t q) {
    const uint32_t hi = uint32_t(q / 100000000), lo = uint32_t(q % 100000000);
    const uint32_t a = lo / 10000, b = lo % 10000;
    twoDigits(d, hi);
    twoDigits(d + 2, a / 100);
    twoDigits(d + 4, a % 100);
    twoDigits(d + 6, b / 100);
    twoDigits(d + 8, b % 100);
}

/// a * 10^s with at most two roundings, false when s is out of the table's reach.
inline bool scaleByPow10(double a, int s, double& m) {
    if (s >= 0 && s <= 22)
        m = a * kPow10[s];
    else if (s < 0 && s >= -22)
        m = a / kPow10[-s];
    else if (s > 22 && s <= 44)
        m = (a * kPow10[22]) * kPow10[s - 22];
    else
        return false;
    return true;
}

char* formatTableSlow(char* out, double v) {
    return std::to_chars(out, out + kMaxFormattedDouble, v, std::chars_format::general, 10).ptr;
}

}  // namespace

char* formatTable(char* out, double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const int biased = int((bits >> 52) & 0x7ff);
    if (biased == 0 || biased == 0x7ff) {  // zero, subnormal, infinity, NaN
        if (v != 0 || std::isnan(v)) return formatTableSlow(out, v);
        if (bits >> 63) *out++ = '-';
        *out++ = '0';
        return out;
    }
    const double a = std::fabs(v);
    // 2^e2 <= a < 2^(e2+1); e10 = floor(e2 log10 2) (exact for |e2| < 1650)
    // is floor(log10 a) or one less.
    const int e2 = biased - 1023;
    int e10 = int((int64_t(e2) * 78913) >> 18);
    double m;
    if (!scaleByPow10(a, 9 - e10, m)) return formatTableSlow(out, v);
    if (m >= 1e10) {
        ++e10;
        if (!scaleByPow10(a, 9 - e10, m)) return formatTableSlow(out, v);
    }
    // m = a 10^(9 - e10) in [1e9, 1e10) within a relative 2.3e-16 (absolute
    // 2.3e-6): rounding it to an integer is exact unless its fraction is near 1/2.
    const double whole = std::floor(m), fraction = m - whole;
    if (std::fabs(fraction - 0.5) < 1e-4) return formatTableSlow(out, v);
    uint64_t q = uint64_t(whole) + (fraction > 0.5 ? 1 : 0);
    if (q >= 10000000000ULL) {  // rounded up to the next power of ten
        q = 1000000000ULL;
        ++e10;
    }
    // The digits, then fixed-size copies that may run past the visible end
    // (within kMaxFormattedDouble): no variable-length copies, few branches.
    char d[32];
    tenDigits(d, q);
    std::memset(d + 10, '0', 16);
    int nd = 10;  // significant digits without trailing zeros
    while (nd > 1 && d[nd - 1] == '0') --nd;

    out[0] = '-';
    out += bits >> 63;
    if (e10 < -4 || e10 >= 10) {  // d.ddde+XX
        out[0] = d[0];
        out[1] = '.';
        std::memcpy(out + 2, d + 1, 9);
        out += nd > 1 ? nd + 1 : 1;
        out[0] = 'e';
        out[1] = e10 < 0 ? '-' : '+';
        const int x = e10 < 0 ? -e10 : e10;
        if (x >= 100) {
            out[2] = char('0' + x / 100);
            twoDigits(out + 3, uint32_t(x % 100));
            return out + 5;
        }
        twoDigits(out + 2, uint32_t(x));
        return out + 4;
    }
    if (e10 >= 0) {  // ddd.ddd
        const int intDigits = e10 + 1;
        std::memcpy(out, d, 16);
        out[intDigits] = '.';
        std::memcpy(out + intDigits + 1, d + intDigits, 16);
        return out + (nd > intDigits ? nd + 1 : intDigits);
    }
    // 0.000ddd
    std::memcpy(out, "0.000000", 8);
    const int zeros = -e10 - 1;
    std::memcpy(out + 2 + zeros, d, 16);
    return out + 2 + zeros + nd;
}

std::optional<double> readReal(std::string_view text, RealRange range) {
    double v = 0;
    if (readRealInto(text, range, v) != RealRead::Ok) return std::nullopt;
    return v;
}

std::optional<long> readInteger(std::string_view t) {
    const size_t sign = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
    if (t.size() == sign || !isDigit(t[sign])) return std::nullopt;  // from_chars reads the rest
    long v = 0;
    const char* begin = t.data() + (t[0] == '+' ? 1 : 0);
    const auto r = std::from_chars(begin, t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
    return v;
}

namespace {

/// The finite real `item` spells (text itself, or an element of the list text), or ConfigError(key, text,
/// ..).
double finiteReal(const std::string& key, const std::string& text, const std::string& item, bool element) {
    double v = 0;
    switch (readRealInto(item, RealRange::Finite, v)) {
        case RealRead::Ok:
            return v;
        case RealRead::NonFinite:
            throw ConfigError(key, text, "must be finite");
        case RealRead::OutOfRange:
            throw ConfigError(key, text,
                              !element ? "out of range (beyond 1.8e308, or not 0 and below 2.2e-308)"
                                       : "element '" + oneLine(item, kQuoteChars) + "' is out of range");
        case RealRead::NotANumber:
            break;
    }
    throw ConfigError(key, text, "expected a number");
}

}  // namespace

double parseReal(const std::string& key, const std::string& text) {
    return finiteReal(key, text, text, false);
}

long parseInteger(const std::string& key, const std::string& text) {
    const auto v = readInteger(text);
    if (!v) throw ConfigError(key, text, "expected an integer");
    return *v;
}

long parseInteger(const std::string& key, const std::string& text, long min, long max) {
    const auto v = readInteger(text);
    if (!v || *v < min || *v > max)
        throw ConfigError(key, text,
                          "expected an integer from " + std::to_string(min) + " to " + std::to_string(max));
    return *v;
}

std::vector<double> parseRealList(const std::string& key, const std::string& text) {
    std::vector<double> out;
    if (trim(text).empty()) return out;
    for (const std::string& item : split(text, ',')) {
        if (item.empty()) throw ConfigError(key, text, "empty element in comma-separated list");
        out.push_back(finiteReal(key, text, item, true));
    }
    return out;
}

std::string formatExact(double v) {
    if (!std::isfinite(v) || v == 0) return formatTable(v);  // nan, inf, -inf, 0, -0: as %g
    // The shortest digits that round-trip, d.ddde[+-]XX.
    char sci[40];
    const auto r = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
    const std::string_view s(sci, size_t(r.ptr - sci));
    const size_t e = s.find('e');
    const bool negative = s[0] == '-';
    std::string digits;
    for (size_t i = negative ? 1 : 0; i < e; ++i)
        if (s[i] != '.') digits += s[i];
    int x = 0;
    std::from_chars(s.data() + e + (s[e + 1] == '+' ? 2 : 1), s.data() + s.size(), x);
    const int n = int(digits.size());
    std::string out = negative ? "-" : "";
    if (x < -4 || x >= std::max(6, n)) {
        out += digits[0];
        if (n > 1) out += "." + digits.substr(1);
        return out + "e" + std::to_string(x);
    }
    if (x < 0) return out + "0." + std::string(size_t(-x - 1), '0') + digits;
    if (x + 1 >= n) return out + digits + std::string(size_t(x + 1 - n), '0');
    return out + digits.substr(0, size_t(x + 1)) + "." + digits.substr(size_t(x + 1));
}

std::string formatExact(const std::vector<double>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + formatExact(v[i]);
    return s;
}

std::string formatTable(double v) {
    char buf[kMaxFormattedDouble];
    return std::string(buf, formatTable(buf, v));
}

double roundSignificant(double v, int digits) {
    if (!std::isfinite(v) || v == 0) return v;
    char buf[48];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific,
                                 std::min(std::max(digits, 1), 17) - 1);
    double out = v;
    std::from_chars(buf, r.ptr, out, std::chars_format::scientific);
    return out;
}

}  // namespace vrths
