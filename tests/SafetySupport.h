#pragma once
// Helpers of the reliability and safety tests.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "TestSupport.h"
#include "models/TimeSeries.h"

namespace vrths::test {

inline std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// The raw JSON text of the first "key": value in json ("" when absent).
/// Good enough for the flat, ordered files vrths writes.
inline std::string jsonRaw(const std::string& json, const std::string& key) {
    const std::string tag = "\"" + key + "\": ";
    const auto p = json.find(tag);
    if (p == std::string::npos) return "";
    const auto b = p + tag.size();
    if (json[b] == '"') return json.substr(b + 1, json.find('"', b + 1) - b - 1);
    const auto e = json.find_first_of(",\n}", b);
    return json.substr(b, e - b);
}

inline double jsonNumber(const std::string& json, const std::string& key) {
    const std::string raw = jsonRaw(json, key);
    return raw.empty() || raw == "null" ? NAN : std::stod(raw);
}

inline double maxAbsColumn(const TimeSeries& ts, const char* name) {
    double m = 0;
    for (double v : ts.get(name)) m = std::max(m, std::abs(v));
    return m;
}

/// Polls cond every 20 ms for up to `seconds` (a generous bound, not a timing check); whether it came.
inline bool pollFor(const std::function<bool()>& cond, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (cond()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return cond();
}

/// The size of the file at path, 0 when it is not there.
inline uintmax_t fileSizeOrZero(const std::string& path) {
    std::error_code ec;
    const uintmax_t n = std::filesystem::file_size(path, ec);
    return ec ? 0 : n;
}

/// Files under dir whose name ends in .part.
inline std::vector<std::string> partFiles(const std::string& dir) {
    std::vector<std::string> parts;
    std::error_code ec;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec))
        if (e.path().extension() == ".part") parts.push_back(e.path().string());
    return parts;
}

/// Every limit off but `keep` (a test sets the one it exercises).
inline std::string limitsOffExcept(const std::string& keep = "") {
    std::string args;
    for (const char* key :
         {"limits.stroke", "limits.velocity", "limits.force", "limits.pressure", "limits.tracking_error",
          "limits.specimen_acceleration", "limits.valve_saturation_samples"})
        if (key != keep) args += std::string(" --") + key + " 0";
    return args;
}

}  // namespace vrths::test
