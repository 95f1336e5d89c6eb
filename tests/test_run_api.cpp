// The run API (apps/runs/Run.h) as a library user calls it: a case built
// from a Config runs in memory, writes the run directory only when asked,
// runs on several threads at once, refuses bad input before anything is
// written and returns an interlock as a result, not an exception.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "apps/runs/Run.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"

using namespace vrths;
namespace fs = std::filesystem;

namespace {

Config baseConfig() {
    ControllerRegistry::instance();
    declareBridgeParameters();
    Config cfg;
    cfg.set("controller", "drc");
    cfg.set("engine", "reference");
    cfg.set("chirp.duration", "1");
    return cfg;
}

std::string tempDir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("vrths_run_api_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(d);
    return d.string();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// 100*std(a - b)/std(b): J2's definition, written out here.
double nrmsByHand(const std::vector<double>& a, const std::vector<double>& b) {
    const size_t n = b.size();
    double me = 0, mb = 0;
    for (size_t i = 0; i < n; ++i) {
        me += a[i] - b[i];
        mb += b[i];
    }
    me /= double(n);
    mb /= double(n);
    double se = 0, sb = 0;
    for (size_t i = 0; i < n; ++i) {
        se += (a[i] - b[i] - me) * (a[i] - b[i] - me);
        sb += (b[i] - mb) * (b[i] - mb);
    }
    return 100.0 * std::sqrt(se / sb);
}

}  // namespace

TEST(RunApi, RunsInMemoryWithoutWritingAndTheFilesMatchTheResult) {
    const Case c = Case::chirp(baseConfig());
    EXPECT_EQ(c.lastSample(), 1000);
    const RunResult memory = c.run();
    ASSERT_EQ(memory.status, "ok") << memory.message;
    EXPECT_EQ(memory.series().rows(), 1001u);
    EXPECT_EQ(memory.exitStatus(), kExitOk);

    const std::string dir = tempDir("files");
    const RunResult written = c.run(RunOutput{dir});
    for (const char* f : {"config.ini", "metrics.json", "timeseries.csv"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv.part"));
    // The same case twice: the same numbers (seeded noise, a fresh controller each run).
    const auto xm = memory.series().get("x_table"), xw = written.series().get("x_table");
    ASSERT_EQ(xm.size(), xw.size());
    for (size_t i = 0; i < xm.size(); ++i) ASSERT_EQ(xm[i], xw[i]) << i;
    // The file holds the result's rows to the CSV's 10 significant digits.
    const TimeSeries csv = TimeSeries::readCsv(dir + "/timeseries.csv");
    const auto xc = csv.get("x_table");
    ASSERT_EQ(xc.size(), xw.size());
    for (size_t i = 0; i < xc.size(); ++i) ASSERT_NEAR(xc[i], xw[i], 1e-9 * std::abs(xw[i]) + 1e-300) << i;
    const auto trimmed = [](std::string t) {
        while (!t.empty() && std::isspace((unsigned char)t.back())) t.pop_back();
        return t;
    };
    EXPECT_EQ(trimmed(slurp(dir + "/metrics.json")), trimmed(written.metrics.str()))
        << "metrics.json is the result's";
    fs::remove_all(dir);
}

TEST(RunApi, OneCaseRunsOnTwoThreadsAtOnceAsItRunsAlone) {
    for (const char* engine : {"reference", "simbody"}) {
        Config cfg = baseConfig();
        cfg.set("engine", engine);
        cfg.set("chirp.duration", "0.5");
        const Case c = Case::chirp(cfg);
        const RunResult alone = c.run();
        RunResult a, b;
        std::thread ta([&] { a = c.run(); }), tb([&] { b = c.run(); });
        ta.join();
        tb.join();
        for (const RunResult* r : {&a, &b}) {
            ASSERT_EQ(r->status, "ok") << engine;
            for (const char* col : {"x_table", "u_cmd", "p_load"}) {
                const auto x = r->series().get(col), y = alone.series().get(col);
                ASSERT_EQ(x.size(), y.size());
                for (size_t i = 0; i < x.size(); ++i)
                    ASSERT_EQ(x[i], y[i]) << engine << " " << col << " row " << i;
            }
        }
    }
}

TEST(RunApi, BadInputThrowsNamingTheKeyBeforeAnythingIsWritten) {
    Config cfg = baseConfig();
    EXPECT_THROW(cfg.set("chirp.duration", "-1"), ConfigError);  // a single key: refused at once
    cfg.set("chirp.duration", "1e-4");                           // valid alone, shorter than one sample
    try {
        Case::chirp(cfg);
        FAIL() << "a run shorter than one sample was accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("chirp.duration"), std::string::npos) << e.what();
    }
    Config standard = baseConfig();
    standard.set("controller", "standard");
    EXPECT_THROW(Case::chirp(standard), ConfigError);  // the standard model is a vbi coupling
    standard.set("controller", "standard-sampled");
    standard.set("engine", "simbody");
    try {
        Case::vbi(standard);
        FAIL() << "standard-sampled on the Simbody engine was accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("engine"), std::string::npos) << e.what();
    }
}

TEST(RunApi, AnInterlockIsAResultWithItsRecord) {
    Config cfg = baseConfig();
    cfg.set("limits.force", "1");  // 1 N: the first sample with any force trips
    const RunResult r = Case::chirp(cfg).run();
    EXPECT_EQ(r.status, "interlock");
    EXPECT_EQ(r.exitStatus(), kExitStopped);
    ASSERT_TRUE(r.stop().has_value());
    EXPECT_EQ(r.stop()->reason, "limits.force");
    // Every sample up to and including the trip is kept.
    EXPECT_EQ(long(r.series().rows()), r.stop()->sample + 1);
    EXPECT_GT(std::abs(r.series().get("F_actuator").back()), 1.0);
}

TEST(RunApi, TheControllerKeySelectsTheVehicleBridgeModel) {
    EXPECT_EQ(vbiModelOf("standard"), VbiModel::Standard);
    EXPECT_EQ(vbiModelOf("standard-sampled"), VbiModel::StandardSampled);
    EXPECT_EQ(vbiModelOf("drc"), VbiModel::Rths);
    Config cfg = baseConfig();
    cfg.set("controller", "standard");
    const Case standard = Case::vbi(cfg, true);
    EXPECT_FALSE(standard.comparesStandard());  // nothing to compare the standard model with
    EXPECT_EQ(standard.makeController(), nullptr);
}

TEST(RunApi, TheComparisonIsTheWheelsetNrmsAgainstTheStandardRun) {
    Config cfg = baseConfig();
    cfg.set("run.speed_kmh", "400");  // a shorter run
    const RunResult r = Case::vbi(cfg, true).run();
    ASSERT_EQ(r.status, "ok") << r.message;
    ASSERT_TRUE(r.standard);
    const auto xm = r.series().get("x_table"), xs = r.standard->series.get("x_table");
    ASSERT_EQ(xm.size(), xs.size());
    const std::string m = r.metrics.str();
    const auto at = m.find("\"wheelset_nrms_error_percent\":");
    ASSERT_NE(at, std::string::npos) << m;
    const double reported = std::strtod(m.c_str() + at + 30, nullptr);
    const double byHand = nrmsByHand(xm, xs);
    EXPECT_GT(byHand, 0.1);  // a real table is not the ideal one
    EXPECT_NEAR(reported, byHand, 1e-6 * byHand);
}
