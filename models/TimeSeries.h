#pragma once
// TimeSeries: one row per control sample, named columns, SI units. Rows are
// kept in memory (a 20 s run at 1 kHz is 20001 rows) and written as CSV with
// a header row; a run that stops early still writes every row it recorded.
//
// Files never appear half-written: writeCsv, CsvStream and
// writeFileAtomically follow the one rule of models/Files.h (outputTargetOf).
// CsvStream streams the rows of a running run to PATH.part in whole rows,
// flushed at intervals, so even a process killed outright leaves its rows up
// to the last flush in PATH.part (only a kill inside a write() call could cut
// the last of them; rows handed to the stream's writer thread but not yet
// written are lost with it too).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "Files.h"
#include "Numbers.h"

namespace vrths {

void* allocateRowStorage(size_t bytes);
void deallocateRowStorage(void* p, size_t bytes);

/// Allocator of the rows' storage (allocateRowStorage). Blocks of 1 MiB and more are mapped
/// directly (mmap) and advised to use transparent huge pages: a 20 s run at
/// 1 kHz keeps 3-4 MB of rows, which would otherwise be faulted in one 4 KiB
/// page at a time (a few microseconds each in a VM). Smaller blocks come
/// from operator new. Throws std::bad_alloc like std::allocator.
template <class T>
struct RowStorageAllocator {
    using value_type = T;
    RowStorageAllocator() = default;
    template <class U>
    RowStorageAllocator(const RowStorageAllocator<U>&) {}
    T* allocate(size_t n) { return static_cast<T*>(allocateRowStorage(n * sizeof(T))); }
    void deallocate(T* p, size_t n) { deallocateRowStorage(p, n * sizeof(T)); }
    template <class U>
    bool operator==(const RowStorageAllocator<U>&) const {
        return true;
    }
    template <class U>
    bool operator!=(const RowStorageAllocator<U>&) const {
        return false;
    }
};

class TimeSeries {
public:
    TimeSeries() = default;
    explicit TimeSeries(std::vector<std::string> columns) : m_columns(std::move(columns)) {}

    const std::vector<std::string>& columns() const { return m_columns; }
    /// Index of a column, or -1.
    int column(const std::string& name) const;
    /// Appends a row; its size must equal the number of columns.
    void append(const std::vector<double>& row);
    /// Appends a row of columns().size() values.
    void append(const double* row) { m_data.insert(m_data.end(), row, row + m_columns.size()); }
    /// Reserves storage for `rows` rows in all (a hint; more may be appended).
    void reserveRows(size_t rows) { m_data.reserve(rows * m_columns.size()); }
    size_t rows() const { return m_columns.empty() ? 0 : m_data.size() / m_columns.size(); }
    /// Drops every row, keeping the columns and the storage.
    void clearRows() { m_data.clear(); }
    double at(size_t row, int col) const { return m_data[row * m_columns.size() + size_t(col)]; }
    /// A whole column by name; throws std::runtime_error if absent.
    std::vector<double> get(const std::string& name) const;

    void writeCsv(const std::string& path) const;
    /// Reads a CSV written by writeCsv (header row, numbers). Bounded for
    /// any input: lines of at most kMaxCsvLine characters, at most
    /// kMaxCsvColumns columns; every field must be a whole number (or nan,
    /// inf). Throws std::runtime_error naming the file and line, in one
    /// printable line (models/Text.h oneLine).
    static TimeSeries readCsv(const std::string& path);
    static constexpr size_t kMaxCsvLine = size_t(1) << 20;
    static constexpr size_t kMaxCsvColumns = 4096;

private:
    std::vector<std::string> m_columns;
    std::vector<double, RowStorageAllocator<double>> m_data;  // row-major
};

/// Appends one CSV row to out: the values in the table format
/// (models/Numbers.h formatTable: %.10g), comma-separated, a newline.
void appendCsvRow(std::string& out, const double* values, size_t n);

/// Writes text to PATH.part, flushes it to disk and renames it to PATH; a
/// PATH that is no regular file (a device, a FIFO) is written through
/// (models/Files.h outputTargetOf). Throws std::runtime_error naming the
/// file (ENOSPC of /dev/full too); a failed .part is removed.
void writeFileAtomically(const std::string& path, const std::string& text);

/// Streams CSV rows to PATH.part while a run goes on. row() only copies
/// the values into a chunk; a writer thread of the stream formats full
/// chunks and write()s them in whole rows, so the formatting runs beside the
/// simulation (the rows reach the file in order, byte for byte what
/// appendCsvRow makes). A chunk goes to the writer when it holds 16384
/// values and, at the latest, flushInterval seconds of wall time (read on
/// the coarse monotonic clock, a few ms resolution) after the last hand-over.
/// flush() hands over the rest and waits until the writer has written
/// everything; commit() flushes, syncs and renames the file to PATH (a PATH
/// written through, outputTargetOf, gets the rows directly, no .part). Without
/// commit() the .part file stays (the destructor flushes and closes it): it
/// is what a run that did not finish left. A write error (a full disk, a
/// file over the size limit, the file or its directory removed) is thrown
/// by the next row(), flush() or commit() and by every one after it: a
/// stream that failed once never renames its .part to PATH. A failed write
/// leaves the .part cut back to its last whole row.
class CsvStream {
public:
    explicit CsvStream(const std::string& path, double flushInterval = 0.5);
    ~CsvStream();
    CsvStream(const CsvStream&) = delete;
    CsvStream& operator=(const CsvStream&) = delete;

    /// The header row, written at once (after any rows handed over before).
    void header(const std::vector<std::string>& columns);
    void row(const std::vector<double>& values) { row(values.data(), values.size()); }
    void row(const double* values, size_t n);
    /// Writes the buffered rows now (returns once they are written).
    void flush();
    /// Flushes, syncs, closes and renames PATH.part to PATH. Idempotent.
    void commit();

    const std::string& path() const { return m_path; }
    /// Where the rows go until commit: PATH.part (beside a symbolic link's
    /// target), or PATH itself written through.
    std::string partPath() const { return m_target.written(); }
    long rowsStreamed() const { return m_rows; }

private:
    struct Chunk;
    class Writer;
    void handOver();
    void throwIfFailed();  // the first write error, again and again
    std::string m_path;
    OutputTarget m_target;  // what PATH names: replaced through a .part or written through
    std::string m_error;    // the first write error; empty while none
    int m_fd = -1;
    std::unique_ptr<Writer> m_writer;  // null after commit
    std::unique_ptr<Chunk> m_chunk;    // the rows not yet handed over
    double m_interval;                 // [s]
    double m_lastHandOver;             // coarse monotonic time [s]
    long m_rows = 0;
    bool m_committed = false;
};

}  // namespace vrths
