#include "TimeSeries.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <time.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

namespace vrths {

namespace {

constexpr size_t kMappedStorage = size_t(1) << 20;  // blocks from this size on are mapped
constexpr size_t kHugePage = size_t(2) << 20;

size_t mappedLength(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

}  // namespace

// The size decides the path, so deallocation finds the block's origin from it.
void* allocateRowStorage(size_t bytes) {
    if (bytes < kMappedStorage) return ::operator new(bytes);
    // Over-map by a huge page and trim, so that the block starts on a huge
    // page boundary (the kernel backs only aligned 2 MiB ranges with them).
    const size_t length = mappedLength(bytes);
    void* raw = ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = uintptr_t(raw), aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
    if (aligned > start) ::munmap(raw, aligned - start);
    if (const size_t tail = start + kHugePage - aligned) ::munmap(reinterpret_cast<void*>(aligned + length), tail);
    void* p = reinterpret_cast<void*>(aligned);
    ::madvise(p, length, MADV_HUGEPAGE);  // advice only: without THP the pages stay 4 KiB
    return p;
}

void deallocateRowStorage(void* p, size_t bytes) {
    if (bytes < kMappedStorage) ::operator delete(p);
    else ::munmap(p, mappedLength(bytes));
}

int TimeSeries::column(const std::string& name) const {
    for (size_t i = 0; i < m_columns.size(); ++i)
        if (m_columns[i] == name) return int(i);
    return -1;
}

void TimeSeries::append(const std::vector<double>& row) {
    if (row.size() != m_columns.size())
        throw std::logic_error("TimeSeries::append: row has " + std::to_string(row.size()) +
                               " values for " + std::to_string(m_columns.size()) + " columns");
    m_data.insert(m_data.end(), row.begin(), row.end());
}

std::vector<double> TimeSeries::get(const std::string& name) const {
    const int c = column(name);
    if (c < 0) throw std::runtime_error("time series has no column '" + name + "'");
    std::vector<double> out(rows());
    for (size_t r = 0; r < out.size(); ++r) out[r] = at(r, c);
    return out;
}

namespace {

std::string csvHeader(const std::vector<std::string>& columns) {
    std::string h;
    for (size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i];
    return h + "\n";
}

/// Writes all of data to fd; throws naming path.
void writeAll(int fd, const char* data, size_t size, const std::string& path) {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error("error while writing " + path + ": " + std::strerror(errno));
        }
        data += n;
        size -= size_t(n);
    }
}

int openForWriting(const std::string& path) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    return fd;
}

void syncCloseRename(int fd, const std::string& part, const std::string& path) {
    const bool synced = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: a file system without fsync
    const bool closed = ::close(fd) == 0;
    if (!synced || !closed) throw std::runtime_error("error while writing " + part + ": " + std::strerror(errno));
    if (std::rename(part.c_str(), path.c_str()) != 0)
        throw std::runtime_error("cannot rename " + part + " to " + path + ": " + std::strerror(errno));
}

}  // namespace

namespace {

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
    if (s >= 0 && s <= 22) m = a * kPow10[s];
    else if (s < 0 && s >= -22) m = a / kPow10[-s];
    else if (s > 22 && s <= 44) m = (a * kPow10[22]) * kPow10[s - 22];
    else return false;
    return true;
}

char* formatDouble10Slow(char* out, double v) {
    return std::to_chars(out, out + kMaxFormattedDouble, v, std::chars_format::general, 10).ptr;
}

}  // namespace

char* formatDouble10(char* out, double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const int biased = int((bits >> 52) & 0x7ff);
    if (biased == 0 || biased == 0x7ff) {  // zero, subnormal, infinity, NaN
        if (v != 0 || std::isnan(v)) return formatDouble10Slow(out, v);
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
    if (!scaleByPow10(a, 9 - e10, m)) return formatDouble10Slow(out, v);
    if (m >= 1e10) {
        ++e10;
        if (!scaleByPow10(a, 9 - e10, m)) return formatDouble10Slow(out, v);
    }
    // m = a 10^(9 - e10) in [1e9, 1e10) within a relative 2.3e-16 (absolute
    // 2.3e-6): rounding it to an integer is exact unless its fraction is near 1/2.
    const double whole = std::floor(m), fraction = m - whole;
    if (std::fabs(fraction - 0.5) < 1e-4) return formatDouble10Slow(out, v);
    uint64_t q = uint64_t(whole) + (fraction > 0.5 ? 1 : 0);
    if (q >= 10000000000ULL) {  // rounded up to the next power of ten
        q = 1000000000ULL;
        ++e10;
    }
    char d[10];
    tenDigits(d, q);
    int nd = 10;  // significant digits without trailing zeros
    while (nd > 1 && d[nd - 1] == '0') --nd;

    if (bits >> 63) *out++ = '-';
    if (e10 < -4 || e10 >= 10) {  // d.ddde+XX
        *out++ = d[0];
        if (nd > 1) {
            *out++ = '.';
            std::memcpy(out, d + 1, size_t(nd - 1));
            out += nd - 1;
        }
        *out++ = 'e';
        *out++ = e10 < 0 ? '-' : '+';
        const int x = e10 < 0 ? -e10 : e10;
        if (x >= 100) {
            *out++ = char('0' + x / 100);
            twoDigits(out, uint32_t(x % 100));
        } else {
            twoDigits(out, uint32_t(x));
        }
        return out + 2;
    }
    if (e10 >= 0) {  // ddd.ddd
        const int intDigits = e10 + 1;
        std::memcpy(out, d, size_t(intDigits));
        out += intDigits;
        if (nd > intDigits) {
            *out++ = '.';
            std::memcpy(out, d + intDigits, size_t(nd - intDigits));
            out += nd - intDigits;
        }
        return out;
    }
    // 0.000ddd
    *out++ = '0';
    *out++ = '.';
    for (int z = -1; z > e10; --z) *out++ = '0';
    std::memcpy(out, d, size_t(nd));
    return out + nd;
}

char* formatCsvRow(char* out, const double* values, size_t n) {
    for (size_t c = 0; c < n; ++c) {
        if (c) *out++ = ',';
        out = formatDouble10(out, values[c]);
    }
    *out++ = '\n';
    return out;
}

void appendCsvRow(std::string& out, const double* values, size_t n) {
    const size_t old = out.size();
    out.resize(old + n * (kMaxFormattedDouble + 1) + 1);
    char* end = formatCsvRow(&out[old], values, n);
    out.resize(size_t(end - out.data()));
}

void writeFileAtomically(const std::string& path, const std::string& text) {
    const std::string part = path + ".part";
    const int fd = openForWriting(part);
    try {
        writeAll(fd, text.data(), text.size(), part);
    } catch (...) {
        ::close(fd);
        std::remove(part.c_str());
        throw;
    }
    syncCloseRename(fd, part, path);
}

void TimeSeries::writeCsv(const std::string& path) const {
    std::string text = csvHeader(m_columns);
    const size_t n = m_columns.size();
    text.reserve(text.size() + rows() * n * 12);
    for (size_t r = 0; r < rows(); ++r) appendCsvRow(text, &m_data[r * n], n);
    writeFileAtomically(path, text);
}

namespace {

constexpr size_t kStreamChunk = 1u << 18;  // bytes buffered before a write()

/// CLOCK_MONOTONIC_COARSE [s]: a few ms resolution at a fraction of the cost
/// of the fine clock, enough for flush intervals of a tenth of a second and more.
double coarseSeconds() {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC_COARSE, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

CsvStream::CsvStream(const std::string& path, double flushInterval)
    : m_path(path), m_fd(openForWriting(path + ".part")), m_interval(flushInterval),
      m_lastFlush(coarseSeconds()) {
    m_buffer.resize(kStreamChunk + (1u << 14));
}

CsvStream::~CsvStream() {
    if (m_fd < 0) return;
    try {
        flush();
    } catch (...) {
        // a destructor must not throw; the rows flushed before stay
    }
    ::close(m_fd);
}

void CsvStream::header(const std::vector<std::string>& columns) {
    const std::string h = csvHeader(columns);
    if (m_buffer.size() < m_used + h.size()) m_buffer.resize(m_used + h.size());
    std::memcpy(m_buffer.data() + m_used, h.data(), h.size());
    m_used += h.size();
    flush();
}

void CsvStream::row(const double* values, size_t n) {
    const size_t room = n * (kMaxFormattedDouble + 1) + 1;
    if (m_buffer.size() < m_used + room) {
        flush();  // (a no-op after commit: the buffer then only grows)
        if (m_buffer.size() < m_used + room) m_buffer.resize(m_used + room);
    }
    m_used = size_t(formatCsvRow(m_buffer.data() + m_used, values, n) - m_buffer.data());
    ++m_rows;
    if (m_used >= kStreamChunk || coarseSeconds() - m_lastFlush >= m_interval) flush();
}

void CsvStream::flush() {
    if (m_fd < 0) return;
    writeAll(m_fd, m_buffer.data(), m_used, partPath());
    m_used = 0;
    m_lastFlush = coarseSeconds();
}

void CsvStream::commit() {
    if (m_committed) return;
    flush();
    const int fd = m_fd;
    m_fd = -1;
    m_committed = true;
    syncCloseRename(fd, partPath(), m_path);
}

TimeSeries TimeSeries::readCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
    std::vector<std::string> cols;
    {
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cols.push_back(c);
    }
    TimeSeries ts(cols);
    std::vector<double> row(cols.size());
    size_t lineNo = 1;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.empty()) continue;
        std::stringstream ss(line);
        std::string v;
        size_t i = 0;
        while (std::getline(ss, v, ',')) {
            if (i >= cols.size()) break;
            row[i++] = std::stod(v);
        }
        if (i != cols.size())
            throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": wrong number of values");
        ts.append(row);
    }
    return ts;
}

}  // namespace vrths
