#include "TimeSeries.h"

#include <cstdio>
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

void TimeSeries::writeCsv(const std::string& path) const {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + path);
    std::vector<char> buffer(1 << 16);
    std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
    for (size_t i = 0; i < m_columns.size(); ++i)
        std::fprintf(f, "%s%s", i ? "," : "", m_columns[i].c_str());
    std::fputc('\n', f);
    const size_t n = m_columns.size();
    for (size_t r = 0; r < rows(); ++r) {
        for (size_t c = 0; c < n; ++c) std::fprintf(f, "%s%.10g", c ? "," : "", m_data[r * n + c]);
        std::fputc('\n', f);
    }
    const bool ok = std::ferror(f) == 0;
    std::fclose(f);
    if (!ok) throw std::runtime_error("error while writing " + path);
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
