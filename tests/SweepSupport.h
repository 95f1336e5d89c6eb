#pragma once
// Helpers of the sweep tests (test_sweep.cpp, test_survive.cpp): results.csv
// read without the columns that measure the machine, and mpirun's command.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.h"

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

/// 12 chirps of 30 s on the reference engine: long enough to be running
/// when a kill or a signal comes, short enough for a test.
inline const char* const kTwelveChirps =
    "[base]\nengine = reference\ncontroller = outer\nchirp.duration = 30\n"
    "[axes]\nrun.seed = 1:12\n[sweep]\ncommand = chirp\n";

/// tempPath(name), with "_isolated" after it for the mode " --isolate".
inline std::string outFor(const std::string& name, const std::string& mode) {
    return tempPath(name + std::string(mode.empty() ? "" : "_isolated"));
}

/// Writes a study file `text` at tempPath(name + ".ini"); its path.
inline std::string writeStudy(const std::string& name, const std::string& text) {
    const std::string path = tempPath(name + ".ini");
    std::ofstream(path) << text;
    return path;
}

/// `vrths sweep --study study --out out` and `extra`; its exit status (stderr to err).
inline int runSweep(const std::string& study, const std::string& out, const std::string& extra,
                    std::string* err) {
    return runVrths("sweep --study " + study + " --out " + out + extra, err);
}

/// Sweeps `study` with 2 workers into ref, the table a test compares with.
inline void sweepReference(const std::string& study, const std::string& ref) {
    std::string err;
    ASSERT_EQ(runSweep(study, ref, " --workers 2", &err), 0) << err;
}

/// Resumes the sweep of `study` in out (2 workers, `mode` added) after
/// `finished` of its 12 cases had finished: it ends with 0, runs only the
/// rest, and its table is the uninterrupted one in ref.
inline void expectResumedToReference(const std::string& study, const std::string& out, const std::string& ref,
                                     const std::string& mode, size_t finished) {
    std::string err;
    ASSERT_EQ(runSweep(study, out, " --workers 2" + mode, &err), 0) << err;
    EXPECT_NE(
        err.find(std::to_string(finished) + " finished before, " + std::to_string(12 - finished) + " to run"),
        std::string::npos)
        << err;
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(ref + "/results.csv")) << mode;
}

/// Removes each path (a file, or a directory with what it holds).
inline void removePaths(std::initializer_list<std::string> paths) {
    for (const std::string& path : paths) std::filesystem::remove_all(path);
}

}  // namespace vrths::test
