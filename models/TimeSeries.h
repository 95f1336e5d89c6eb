#pragma once
// TimeSeries: one row per control sample, named columns, SI units. Rows are
// kept in memory (a 20 s run at 1 kHz is 20001 rows) and written as CSV with
// a header row; a run that stops early still writes every row it recorded.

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

}  // namespace vrths
