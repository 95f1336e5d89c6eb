#pragma once
// Helpers of the sweep tests (test_sweep.cpp, test_survive.cpp): results.csv
// read without the columns that measure the machine, and mpirun's command.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vrths::test {

/// Columns that measure the machine, not the physics.
inline bool timingColumn(const std::string& name) {
    return name.find("wall_time") != std::string::npos || name.find("real_time_factor") != std::string::npos;
}

inline std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> f;
    std::string item;
    std::istringstream in(line);
    while (std::getline(in, item, ',')) f.push_back(item);
    if (!line.empty() && line.back() == ',') f.push_back("");
    return f;
}

/// results.csv without the timing columns: one string per row.
inline std::vector<std::string> physicsTable(const std::string& csvPath) {
    std::ifstream in(csvPath);
    std::string line;
    std::vector<std::string> rows;
    std::vector<bool> keep;
    while (std::getline(in, line)) {
        const auto f = splitCsv(line);
        if (keep.empty())
            for (const auto& name : f) keep.push_back(!timingColumn(name));
        std::string row;
        for (size_t i = 0; i < f.size(); ++i)
            if (i < keep.size() && keep[i]) row += f[i] + ",";
        rows.push_back(row);
    }
    return rows;
}

/// results.csv's rows as column -> value, without the timing columns.
inline std::vector<std::map<std::string, std::string>> tableRows(const std::string& csvPath) {
    std::ifstream in(csvPath);
    std::string line;
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        const auto f = splitCsv(line);
        if (header.empty()) {
            header = f;
            continue;
        }
        std::map<std::string, std::string> row;
        for (size_t i = 0; i < f.size() && i < header.size(); ++i)
            if (!timingColumn(header[i])) row[header[i]] = f[i];
        rows.push_back(row);
    }
    return rows;
}

/// The environment an mpirun command line starts with: under the sanitizers
/// (scripts/sanitize.sh sets ASAN_OPTIONS) the ranks are not leak-checked,
/// since Open MPI's runtime keeps, and partly unloads, its allocations at
/// exit, which LeakSanitizer cannot attribute; "" otherwise.
inline std::string mpiSanitizerEnv() {
    return std::getenv("ASAN_OPTIONS") ? "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" " : "";
}

/// mpirun with the loopback settings of scripts/scaling.sh ("" when mpirun is absent).
inline std::string mpirun(int ranks) {
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0) return "";
    return mpiSanitizerEnv() +
           "OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_btl=self,tcp mpirun --oversubscribe --bind-to none " +
           (::getuid() == 0 ? "--allow-run-as-root " : "") + "-np " + std::to_string(ranks) + " ";
}

}  // namespace vrths::test
