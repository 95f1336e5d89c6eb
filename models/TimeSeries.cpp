#include "TimeSeries.h"

#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "Files.h"
#include "Text.h"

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
    void* raw =
        ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = uintptr_t(raw), aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
    if (aligned > start) ::munmap(raw, aligned - start);
    if (const size_t tail = start + kHugePage - aligned)
        ::munmap(reinterpret_cast<void*>(aligned + length), tail);
    void* p = reinterpret_cast<void*>(aligned);
    ::madvise(p, length, MADV_HUGEPAGE);  // advice only: without THP the pages stay 4 KiB
    return p;
}

void deallocateRowStorage(void* p, size_t bytes) {
    if (bytes < kMappedStorage)
        ::operator delete(p);
    else
        ::munmap(p, mappedLength(bytes));
}

int TimeSeries::column(const std::string& name) const {
    const auto it = std::find(m_columns.begin(), m_columns.end(), name);
    return it == m_columns.end() ? -1 : int(it - m_columns.begin());
}

void TimeSeries::append(const std::vector<double>& row) {
    if (row.size() != m_columns.size())
        throw std::logic_error("TimeSeries::append: row has " + std::to_string(row.size()) + " values for " +
                               std::to_string(m_columns.size()) + " columns");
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

/// Writes all of data to fd; throws naming path. written: the bytes that
/// reached the file, also when it throws.
void writeAll(int fd, const char* data, size_t size, const std::string& path, size_t* written = nullptr) {
    size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            if (written) *written = done;
            throw std::runtime_error("error while writing " + path + ": " + std::strerror(errno));
        }
        done += size_t(n);
    }
    if (written) *written = done;
}

/// Appends data (whole lines) to fd: after a failed write (a full disk, a
/// file over the size limit) the file is cut back to the last whole line
/// that reached it, so it still ends after a whole row. Also fails when the
/// file was removed while it is written (its directory deleted under a
/// running run): writing on would only fill an unnamed file. Throws naming path.
void appendWhole(int fd, const char* data, size_t size, const std::string& path) {
    const off_t before = ::lseek(fd, 0, SEEK_CUR);
    size_t written = 0;
    try {
        writeAll(fd, data, size, path, &written);
    } catch (...) {
        size_t keep = written;
        while (keep > 0 && data[keep - 1] != '\n') --keep;
        const off_t end = before + off_t(keep);
        if (before >= 0 && ::ftruncate(fd, end) == 0) ::lseek(fd, end, SEEK_SET);
        throw;
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_nlink == 0)
        throw std::runtime_error("error while writing " + path +
                                 ": the file was removed while it was written (its directory deleted?)");
}

/// One CSV row (appendCsvRow) at out, which must have room for
/// n * (kMaxFormattedDouble + 1) + 1 chars; returns the end.
char* formatCsvRow(char* out, const double* values, size_t n) {
    for (size_t c = 0; c < n; ++c) {
        if (c) *out++ = ',';
        out = formatTable(out, values[c]);
    }
    *out++ = '\n';
    return out;
}

}  // namespace

void appendCsvRow(std::string& out, const double* values, size_t n) {
    const size_t old = out.size();
    out.resize(old + n * (kMaxFormattedDouble + 1) + 1);
    char* end = formatCsvRow(&out[old], values, n);
    out.resize(size_t(end - out.data()));
}

void writeFileAtomically(const std::string& path, const std::string& text) {
    const OutputTarget target = outputTargetOf(path);
    const int fd = openOutput(target);
    // An incomplete file is no use to anyone: a failed .part goes.
    const auto discard = [&target] {
        if (!target.writeThrough) std::remove(target.written().c_str());
    };
    try {
        writeAll(fd, text.data(), text.size(), target.written());
    } catch (...) {
        ::close(fd);
        discard();
        throw;
    }
    try {
        finishOutput(fd, target);
    } catch (...) {
        discard();
        throw;
    }
}

void TimeSeries::writeCsv(const std::string& path) const {
    std::string text = join(m_columns, ",") + "\n";
    const size_t n = m_columns.size();
    text.reserve(text.size() + rows() * n * 12);
    for (size_t r = 0; r < rows(); ++r) appendCsvRow(text, &m_data[r * n], n);
    writeFileAtomically(path, text);
}

namespace {

constexpr size_t kChunkValues = 16384;   // values per hand-over to the writer
constexpr size_t kMaxQueuedChunks = 16;  // row() waits beyond this backlog

/// CLOCK_MONOTONIC_COARSE [s]: a few ms resolution at a fraction of the cost
/// of the fine clock, enough for flush intervals of a tenth of a second and more.
double coarseSeconds() {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC_COARSE, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

/// Rows handed to the writer: their values back to back and each row's length.
struct CsvStream::Chunk {
    std::vector<double> values;
    std::vector<size_t> rowLengths;
    void clear() {
        values.clear();
        rowLengths.clear();
    }
};

/// The stream's writer thread: formats and writes the chunks in the order
/// they were handed over; keeps the first write error for the producer.
class CsvStream::Writer {
public:
    Writer(int fd, std::string path) : m_fd(fd), m_path(std::move(path)), m_thread([this] { run(); }) {}
    ~Writer() {
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_quit = true;
        }
        m_work.notify_one();
        m_thread.join();
    }

    /// Queues a chunk (waits while the backlog is full); returns an empty chunk to fill.
    std::unique_ptr<Chunk> submit(std::unique_ptr<Chunk> chunk) {
        std::unique_lock<std::mutex> lock(m_mutex);
        m_done.wait(lock, [this] { return m_queue.size() < kMaxQueuedChunks || m_error; });
        m_queue.push_back(std::move(chunk));
        std::unique_ptr<Chunk> spare;
        if (!m_spares.empty()) {
            spare = std::move(m_spares.back());
            m_spares.pop_back();
        }
        lock.unlock();
        m_work.notify_one();
        if (spare) return spare;
        auto fresh = std::make_unique<Chunk>();
        fresh->values.reserve(kChunkValues + 1024);
        return fresh;
    }

    /// Waits until every queued chunk is written.
    void drain() {
        std::unique_lock<std::mutex> lock(m_mutex);
        m_done.wait(lock, [this] { return (m_queue.empty() && !m_busy) || m_error; });
    }

    /// Throws the writer's write error, if any (once).
    void rethrow() {
        std::exception_ptr e;
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            std::swap(e, m_error);
        }
        if (e) std::rethrow_exception(e);
    }
    bool failed() const { return m_failed.load(std::memory_order_relaxed); }

private:
    void run() {
        // SIGINT/SIGTERM stay with the other threads (the run's stop request).
        sigset_t stopSignals;
        sigemptyset(&stopSignals);
        sigaddset(&stopSignals, SIGINT);
        sigaddset(&stopSignals, SIGTERM);
        pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);
        std::vector<char> text;
        std::unique_lock<std::mutex> lock(m_mutex);
        for (;;) {
            m_work.wait(lock, [this] { return !m_queue.empty() || m_quit; });
            if (m_queue.empty()) return;  // quit once everything is written
            std::unique_ptr<Chunk> chunk = std::move(m_queue.front());
            m_queue.pop_front();
            m_busy = true;
            lock.unlock();
            try {
                size_t room = 0;
                for (size_t n : chunk->rowLengths) room += n * (kMaxFormattedDouble + 1) + 1;
                if (text.size() < room) text.resize(room);
                char* out = text.data();
                const double* v = chunk->values.data();
                for (size_t n : chunk->rowLengths) {
                    out = formatCsvRow(out, v, n);
                    v += n;
                }
                if (!m_failed.load(std::memory_order_relaxed))
                    appendWhole(m_fd, text.data(), size_t(out - text.data()), m_path);
            } catch (...) {
                std::lock_guard<std::mutex> guard(m_mutex);
                if (!m_failed.load()) m_error = std::current_exception();
                m_failed.store(true);
            }
            chunk->clear();
            lock.lock();
            m_spares.push_back(std::move(chunk));
            m_busy = false;
            m_done.notify_all();
        }
    }

    const int m_fd;
    const std::string m_path;
    std::mutex m_mutex;
    std::condition_variable m_work, m_done;
    std::deque<std::unique_ptr<Chunk>> m_queue;
    std::vector<std::unique_ptr<Chunk>> m_spares;
    bool m_busy = false, m_quit = false;
    std::exception_ptr m_error;
    std::atomic<bool> m_failed{false};
    std::thread m_thread;  // last: starts once the members above exist
};

CsvStream::CsvStream(const std::string& path, double flushInterval)
    : m_path(path),
      m_target(outputTargetOf(path)),
      m_fd(openOutput(m_target)),
      m_chunk(std::make_unique<Chunk>()),
      m_interval(flushInterval),
      m_lastHandOver(coarseSeconds()) {
    m_chunk->values.reserve(kChunkValues + 1024);
    try {
        m_writer = std::make_unique<Writer>(m_fd, partPath());
    } catch (...) {
        ::close(m_fd);
        throw;
    }
}

CsvStream::~CsvStream() {
    if (m_fd < 0) return;
    try {
        flush();
    } catch (...) {
        // a destructor must not throw; the rows written before stay
    }
    m_writer.reset();  // joins the writer
    ::close(m_fd);
}

void CsvStream::handOver() {
    if (!m_chunk->rowLengths.empty()) m_chunk = m_writer->submit(std::move(m_chunk));
    m_lastHandOver = coarseSeconds();
}

void CsvStream::throwIfFailed() {
    if (m_error.empty() && m_writer && m_writer->failed()) {
        try {
            m_writer->rethrow();
        } catch (const std::exception& e) {
            m_error = e.what();
        }
    }
    if (!m_error.empty()) throw std::runtime_error(m_error);
}

void CsvStream::header(const std::vector<std::string>& columns) {
    flush();
    const std::string h = join(columns, ",") + "\n";
    if (m_fd < 0) return;
    try {
        appendWhole(m_fd, h.data(), h.size(), partPath());
    } catch (const std::exception& e) {
        m_error = e.what();
        throw;
    }
}

void CsvStream::row(const double* values, size_t n) {
    m_chunk->values.insert(m_chunk->values.end(), values, values + n);
    m_chunk->rowLengths.push_back(n);
    ++m_rows;
    if (!m_writer) return;  // after commit: the rows are kept in memory, never written
    if (m_writer->failed() || !m_error.empty()) throwIfFailed();
    if (m_chunk->values.size() >= kChunkValues || coarseSeconds() - m_lastHandOver >= m_interval) handOver();
}

void CsvStream::flush() {
    if (m_writer && m_error.empty()) {
        handOver();
        m_writer->drain();
    }
    throwIfFailed();
}

void CsvStream::commit() {
    if (m_committed) return;
    flush();  // a write error stays: the stream never commits what it could not write
    m_writer.reset();
    const int fd = m_fd;
    m_fd = -1;
    try {
        finishOutput(fd, m_target);
    } catch (const std::exception& e) {
        m_error = e.what();
        throw;
    }
    m_committed = true;
}

namespace {

/// One line of `in` into `line` (without the '\n'); false at the end of
/// the input. A line longer than kMaxCsvLine characters is an error: a file
/// without line breaks cannot grow `line` unboundedly.
bool readCsvLine(std::istream& in, std::string& line, const std::string& where) {
    line.clear();
    std::streambuf& buf = *in.rdbuf();
    int c = buf.sbumpc();
    if (c == std::char_traits<char>::eof()) return false;
    for (; c != std::char_traits<char>::eof() && c != '\n'; c = buf.sbumpc()) {
        if (line.size() >= TimeSeries::kMaxCsvLine)
            throw std::runtime_error(where + ": line longer than " + std::to_string(TimeSeries::kMaxCsvLine) +
                                     " characters");
        line.push_back(char(c));
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
}

}  // namespace

TimeSeries TimeSeries::readCsv(const std::string& path) {
    const std::string file = oneLine(path, kQuoteChars);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + file);
    std::string line;
    if (!readCsvLine(in, line, file + ":1")) throw std::runtime_error(file + ": empty file");
    std::vector<std::string> cols;
    {
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) {
            if (cols.size() >= kMaxCsvColumns)
                throw std::runtime_error(file + ":1: more than " + std::to_string(kMaxCsvColumns) +
                                         " columns");
            cols.push_back(c);
        }
    }
    TimeSeries ts(cols);
    std::vector<double> row(cols.size());
    size_t lineNo = 1;
    while (readCsvLine(in, line, file + ":" + std::to_string(lineNo + 1))) {
        ++lineNo;
        if (line.empty()) continue;
        const std::string where = file + ":" + std::to_string(lineNo);
        std::stringstream ss(line);
        std::string v;
        size_t i = 0;
        while (std::getline(ss, v, ',')) {
            if (i >= cols.size()) break;
            // The whole field is the number (the writer's table format, nan
            // and inf of a diverged run): a prefix alone would take "1x" as 1.
            const std::string field = trim(v);
            const auto x = readReal(field, RealRange::Recorded);
            if (!x)
                throw std::runtime_error(where + ": '" + oneLine(field, kQuoteChars) + "' is not a number");
            row[i++] = *x;
        }
        if (i != cols.size()) throw std::runtime_error(where + ": wrong number of values");
        ts.append(row);
    }
    if (in.bad()) throw std::runtime_error(file + ": read error");
    return ts;
}

}  // namespace vrths
