#pragma once
// Shared helpers of the vrths tests.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/engines/Engines.h"
#ifdef VRTHS_BINARY
#include "apps/runs/AllParameters.h"
#endif
#include "controllers/Controller.h"
#include "controllers/NoneController.h"
#include "controllers/loop/SampledLoop.h"

namespace vrths::test {

/// A reference that is a known function of time (the chirp).
class TimeFunctionReference : public ReferenceSource {
public:
    explicit TimeFunctionReference(std::function<double(double)> f) : m_f(std::move(f)) {}
    double reference(long, double t, const Measurement&) override { return m_f(t); }

private:
    std::function<double(double)> m_f;
};

/// What one engine run of a sampled loop gave: its rows, the engine's
/// counts, the samples with the valve clamped.
struct EngineRun {
    TimeSeries series;
    EngineStats stats;
    long saturated = 0;
};

/// Runs samples 0..lastSample of the `none` controller (u = x_r) on the
/// plant with the given reference function, noise off unless sensors say so.
inline EngineRun runOpenLoop(
    const PlantParams& plant, EngineParams engine, std::function<double(double)> reference, long lastSample,
    SensorParams sensors =
        [] {
            SensorParams s;
            s.noise = false;
            return s;
        }(),
    unsigned long seed = 1) {
    NoneController controller;
    TimeFunctionReference ref(std::move(reference));
    SampledLoop loop(controller, ref, sensors, seed, plant.vehicle.massNames());
    EngineRun r;
    r.stats = runEngine(engine, plant, loop, lastSample);
    r.series = loop.series();
    r.saturated = loop.valveSaturatedSamples();
    return r;
}

inline EngineParams engineNamed(const std::string& name) {
    EngineParams e;
    e.engine = name;
    return e;
}

// Only the test executables that may run the binary define VRTHS_BINARY
// (tests/CMakeLists.txt): a unit test calling runVrths does not compile.
#ifdef VRTHS_BINARY
/// Runs the vrths binary with arguments; returns its exit status, stderr in `err`.
inline int runVrths(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
    const std::string errFile = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") +
                                "/vrths_test_stderr_" + std::to_string(::getpid());
    const std::string outFile = errFile + ".out";
    const std::string cmd = std::string(VRTHS_BINARY) + " " + args + " >" + outFile + " 2>" + errFile;
    const int status = std::system(cmd.c_str());
    auto slurp = [](const std::string& path) {
        std::ifstream in(path);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    if (err) *err = slurp(errFile);
    if (out) *out = slurp(outFile);
    std::remove(errFile.c_str());
    std::remove(outFile.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The source tree (README.md, docs/, the toolbox).
inline std::filesystem::path sourceDir() { return std::filesystem::path(VRTHS_SOURCE_DIR); }

/// A configuration of the keys and values given, every parameter declared.
inline Config configOf(std::initializer_list<std::pair<const char*, std::string>> keys) {
    declareAllParameters();
    Config cfg;
    for (const auto& [key, value] : keys) cfg.set(key, value);
    return cfg;
}

/// A chirp of `duration` s with `controller` on the reference engine.
inline Config referenceChirpConfig(const std::string& controller, const std::string& duration) {
    declareAllParameters();
    Config cfg;
    cfg.set("controller", controller);
    cfg.set("engine", "reference");
    cfg.set("chirp.duration", duration);
    return cfg;
}

/// A 1 s drc chirp on the reference engine: a run of a fraction of a second.
inline Config shortDrcChirpConfig() { return referenceChirpConfig("drc", "1"); }
#endif

/// Largest |a_i - b_i| of two equally long signals. Series of different
/// lengths are a test failure (and +infinity), never a comparison of their
/// overlap.
inline double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) {
        ADD_FAILURE() << "maxAbsDiff: series of lengths " << a.size() << " and " << b.size();
        return std::numeric_limits<double>::infinity();
    }
    double d = 0;
    for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
    return d;
}

/// Largest |a_i|.
inline double peakOf(const std::vector<double>& a) {
    double d = 0;
    for (double x : a) d = std::max(d, std::abs(x));
    return d;
}

/// The message of the ConfigError f throws ("" when it throws none).
inline std::string configErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

/// A fresh, empty temporary directory path (not created).
inline std::string tempPath(const std::string& name) {
    const std::string base = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp";
    const std::string p = base + "/vrths_test_" + std::to_string(::getpid()) + "_" + name;
    std::system(("rm -rf '" + p + "'").c_str());
    return p;
}

}  // namespace vrths::test
