#pragma once
// Helpers of the reliability and safety tests.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
