#include "TimeSeries.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vrths {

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

void appendCsvRow(std::string& out, const double* values, size_t n) {
    // std::to_chars(general, 10) formats as printf's %.10g, several times faster.
    char buf[40];
    for (size_t c = 0; c < n; ++c) {
        char* first = buf;
        if (c) *first++ = ',';
        const auto r = std::to_chars(first, buf + sizeof buf, values[c], std::chars_format::general, 10);
        out.append(buf, size_t(r.ptr - buf));
    }
    out += '\n';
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

CsvStream::CsvStream(const std::string& path, double flushInterval)
    : m_path(path), m_fd(openForWriting(path + ".part")), m_interval(flushInterval),
      m_lastFlush(Clock::now()) {
    m_buffer.reserve(1 << 17);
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
    m_buffer += csvHeader(columns);
    flush();
}

void CsvStream::row(const std::vector<double>& values) {
    appendCsvRow(m_buffer, values.data(), values.size());
    ++m_rows;
    if (m_buffer.size() >= (1u << 16) ||
        std::chrono::duration<double>(Clock::now() - m_lastFlush).count() >= m_interval)
        flush();
}

void CsvStream::flush() {
    if (m_fd < 0) return;
    writeAll(m_fd, m_buffer.data(), m_buffer.size(), partPath());
    m_buffer.clear();
    m_lastFlush = Clock::now();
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
