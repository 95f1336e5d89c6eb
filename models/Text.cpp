#include "Text.h"

#include <algorithm>

namespace vrths {

namespace {

constexpr const char* kSpace = " \t\n\v\f\r";

/// Length of the valid UTF-8 sequence at s[i], or 0 when it is not one
/// (bad lead byte, missing continuation, overlong form, surrogate, > U+10FFFF).
std::size_t utf8Length(const std::string& s, std::size_t i) {
    const auto byte = [&s](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char b = byte(i);
    if (b < 0x80) return 1;
    std::size_t n = 0;
    unsigned long cp = 0;
    if (b >= 0xC2 && b <= 0xDF) {
        n = 2;
        cp = b & 0x1F;
    } else if (b >= 0xE0 && b <= 0xEF) {
        n = 3;
        cp = b & 0x0F;
    } else if (b >= 0xF0 && b <= 0xF4) {
        n = 4;
        cp = b & 0x07;
    } else {
        return 0;
    }
    if (i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((byte(i + k) & 0xC0) != 0x80) return 0;
        cp = (cp << 6) | (byte(i + k) & 0x3F);
    }
    if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return n;
}

}  // namespace

std::string trim(const std::string& text) {
    const auto b = text.find_first_not_of(kSpace);
    if (b == std::string::npos) return "";
    const auto e = text.find_last_not_of(kSpace);
    return text.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> out;
    std::size_t begin = 0;
    for (;;) {
        const auto end = text.find(sep, begin);
        out.push_back(trim(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin)));
        if (end == std::string::npos) return out;
        begin = end + 1;
    }
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
    return out;
}

std::string oneLine(const std::string& text, std::size_t maxChars) {
    std::string out;
    std::vector<std::size_t> starts;  // byte offset of each character in out
    for (std::size_t i = 0; i < text.size();) {
        starts.push_back(out.size());
        const unsigned char b = static_cast<unsigned char>(text[i]);
        const std::size_t n = utf8Length(text, i);
        if (b == '\n' || b == '\r' || b == '\t') {
            out += ' ';
        } else if (n == 0 || b < 0x20 || b == 0x7F ||
                   (b == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0)) {
            out += '?';  // C0 and C1 controls, DEL, invalid bytes
        } else {
            out.append(text, i, n);
        }
        i += n ? n : 1;
    }
    if (maxChars != std::string::npos && starts.size() > maxChars)
        out = out.substr(0, starts[maxChars >= 3 ? maxChars - 3 : 0]) + "...";
    return out;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
    // Three rows of the dynamic programme: d[i][j] is the distance between
    // the first i bytes of a and the first j of b.
    std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            row[j] = std::min({previous[j] + 1, row[j - 1] + 1, previous[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                row[j] = std::min(row[j], before[j - 2] + 1);
        }
        before.swap(previous);
        previous.swap(row);
    }
    return previous[b.size()];
}

std::string nearestName(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t bestDistance = std::string::npos;
    for (const std::string& c : candidates) {
        // What a slip may change is judged on the part after the start the
        // two share ("table." of table.nope and table.kp is no likeness).
        std::size_t shared = 0;
        while (shared < word.size() && shared < c.size() && word[shared] == c[shared]) ++shared;
        const std::size_t rest = word.size() - shared;
        const std::size_t allowed = rest <= 4 ? 1 : rest <= 8 ? 2 : 3;
        const std::size_t d = editDistance(word, c);
        if (d <= allowed && d < bestDistance && c != word) {
            best = c;
            bestDistance = d;
        }
    }
    return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& prefix) {
    const std::string near = nearestName(word, candidates);
    return near.empty() ? std::string() : " \u2014 did you mean '" + prefix + near + "'?";
}

}  // namespace vrths
