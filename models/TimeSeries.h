#pragma once
// TimeSeries: one row per control sample, named columns, SI units. Rows are
// kept in memory (a 20 s run at 1 kHz is 20001 rows) and written as CSV with
// a header row; a run that stops early still writes every row it recorded.
//
// Files never appear half-written: writeCsv, CsvStream and
// writeFileAtomically write PATH.part and rename it to PATH when complete
// (rename is atomic on POSIX file systems). CsvStream streams the rows of a
// running run to PATH.part in whole rows, flushed at intervals, so even a
// process killed outright leaves its rows up to the last flush in PATH.part
// (only a kill inside a write() call could cut the last of them).

#include <chrono>
#include <string>
#include <vector>

namespace vrths {

class TimeSeries {
public:
    TimeSeries() = default;
    explicit TimeSeries(std::vector<std::string> columns) : m_columns(std::move(columns)) {}

    const std::vector<std::string>& columns() const { return m_columns; }
    /// Index of a column, or -1.
    int column(const std::string& name) const;
    /// Appends a row; its size must equal the number of columns.
    void append(const std::vector<double>& row);
    size_t rows() const { return m_columns.empty() ? 0 : m_data.size() / m_columns.size(); }
    double at(size_t row, int col) const { return m_data[row * m_columns.size() + size_t(col)]; }
    /// A whole column by name; throws std::runtime_error if absent.
    std::vector<double> get(const std::string& name) const;

    void writeCsv(const std::string& path) const;
    /// Reads a CSV written by writeCsv (header row, numbers).
    static TimeSeries readCsv(const std::string& path);

private:
    std::vector<std::string> m_columns;
    std::vector<double> m_data;  // row-major
};

/// Appends one CSV row (values as %.10g, comma-separated, newline) to out.
void appendCsvRow(std::string& out, const double* values, size_t n);

/// Writes text to PATH.part, flushes it to disk and renames it to PATH.
/// Throws std::runtime_error naming the file.
void writeFileAtomically(const std::string& path, const std::string& text);

/// Streams CSV rows to PATH.part while a run goes on. Rows are buffered and
/// written whole: at least every flushInterval seconds of wall time and
/// whenever 64 KiB are buffered. commit() writes the rest and renames the
/// file to PATH. Without commit() the .part file stays (the destructor only
/// flushes and closes it): it is what a run that did not finish left.
class CsvStream {
public:
    explicit CsvStream(const std::string& path, double flushInterval = 0.5);
    ~CsvStream();
    CsvStream(const CsvStream&) = delete;
    CsvStream& operator=(const CsvStream&) = delete;

    void header(const std::vector<std::string>& columns);
    void row(const std::vector<double>& values);
    /// Writes the buffered rows now.
    void flush();
    /// Flushes, syncs, closes and renames PATH.part to PATH. Idempotent.
    void commit();

    const std::string& path() const { return m_path; }
    std::string partPath() const { return m_path + ".part"; }
    long rowsStreamed() const { return m_rows; }

private:
    using Clock = std::chrono::steady_clock;
    std::string m_path;
    int m_fd = -1;
    std::string m_buffer;
    double m_interval;
    Clock::time_point m_lastFlush;
    long m_rows = 0;
    bool m_committed = false;
};

}  // namespace vrths
