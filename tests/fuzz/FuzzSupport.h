#pragma once
// Helpers of the fuzz harnesses (tests/fuzz/README.md): the properties every
// reader of outside input must keep, checked by trapping so libFuzzer (and
// the replay tests) report a violation as a crash.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace vrths::fuzz {

/// Longest message a reader may throw for any input (characters, i.e. code
/// points): the quotes of input are clipped to kQuoteChars (120) each, so a
/// message with a short source name stays well below.
constexpr std::size_t kMaxMessageChars = 300;

/// Stops with a message libFuzzer shows above its crash report.
[[noreturn]] inline void violated(const char* what, const std::string& text) {
    std::fprintf(stderr, "fuzz property violated: %s: [%s]\n", what, text.c_str());
    __builtin_trap();
}

/// The number of code points of `text` when it is valid UTF-8 with no C0 or
/// C1 control character and no DEL; -1 otherwise. Independent of
/// models/Text.h (whose oneLine the readers use).
inline long printableCodePoints(const std::string& text) {
    long n = 0;
    for (std::size_t i = 0; i < text.size(); ++n) {
        const unsigned char b = static_cast<unsigned char>(text[i]);
        std::size_t len = 0;
        unsigned long cp = 0;
        if (b < 0x80) {
            len = 1;
            cp = b;
        } else if ((b & 0xE0) == 0xC0) {
            len = 2;
            cp = b & 0x1F;
        } else if ((b & 0xF0) == 0xE0) {
            len = 3;
            cp = b & 0x0F;
        } else if ((b & 0xF8) == 0xF0) {
            len = 4;
            cp = b & 0x07;
        } else {
            return -1;
        }
        if (i + len > text.size()) return -1;
        for (std::size_t k = 1; k < len; ++k) {
            const unsigned char c = static_cast<unsigned char>(text[i + k]);
            if ((c & 0xC0) != 0x80) return -1;
            cp = (cp << 6) | (c & 0x3F);
        }
        const unsigned long least[] = {0, 0, 0x80, 0x800, 0x10000};
        if (cp < least[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
            return -1;                                                        // overlong, surrogate
        if (cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp < 0xA0)) return -1;  // controls
        i += len;
    }
    return n;
}

/// A reader's error message: one printable line of at most kMaxMessageChars.
inline void checkMessage(const std::string& message) {
    const long n = printableCodePoints(message);
    if (n < 0) violated("message not printable one-line UTF-8", message);
    if (std::size_t(n) > kMaxMessageChars) violated("message longer than kMaxMessageChars", message);
    if (n == 0) violated("empty message", message);
}

/// An in-memory file holding the input, for readers that take a path:
/// /proc/self/fd/N opens it anew at offset 0. One per harness, rewritten for
/// every input.
class InputFile {
public:
    explicit InputFile(const char* name) : m_fd(memfd_create(name, 0)) {
        if (m_fd < 0) violated("memfd_create failed", name);
        m_path = "/proc/self/fd/" + std::to_string(m_fd);
    }
    const std::string& write(const uint8_t* data, std::size_t size) {
        if (ftruncate(m_fd, 0) != 0 || pwrite(m_fd, data, size, 0) != ssize_t(size))
            violated("cannot write the memfd", m_path);
        return m_path;
    }
    const std::string& path() const { return m_path; }

private:
    int m_fd;
    std::string m_path;
};

}  // namespace vrths::fuzz
