// The run API (apps/runs/Run.h) as a library user calls it: a case built
// from a Config runs in memory, writes the run directory only when asked,
// runs on several threads at once, refuses bad input before anything is
// written and returns an interlock as a result, not an exception.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Run.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"
#include "models/Metrics.h"

using namespace vrths;
namespace fs = std::filesystem;

namespace {

Config baseConfig() { return test::shortDrcChirpConfig(); }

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
    ASSERT_EQ(memory.status, RunStatus::Ok) << memory.message;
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
            ASSERT_EQ(r->status, RunStatus::Ok) << engine;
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
    EXPECT_EQ(r.status, RunStatus::Interlock);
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
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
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

namespace {

/// A chirp of `repeat` sweeps of 2 s on the reference engine with 2 s windows.
Config windowedConfig(long repeat, bool keepSeries) {
    Config cfg = baseConfig();
    cfg.set("chirp.duration", "2");
    cfg.set("chirp.repeat", std::to_string(repeat));
    cfg.set("metrics.window", "2");
    cfg.set("metrics.keep_series", keepSeries ? "on" : "off");
    return cfg;
}

std::vector<double> slice(const std::vector<double>& x, size_t first, size_t count) {
    return std::vector<double>(x.begin() + long(first), x.begin() + long(first + count));
}

double meanByHand(const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v;
    return s / double(x.size());
}

}  // namespace

TEST(RunApi, RepeatedChirpSweepsAgainEveryDuration) {
    const RunResult r = Case::chirp(windowedConfig(3, true)).run();
    ASSERT_EQ(r.status, RunStatus::Ok);
    const std::vector<double> xr = r.series().get("x_ref"), t = r.series().get("t");
    ASSERT_EQ(xr.size(), 6001u);  // 3 sweeps of 2000 samples and the last sample
    EXPECT_NEAR(t.back(), 6.0, 1e-12);
    Config single = baseConfig();
    single.set("chirp.duration", "2");
    const ChirpParams once = ChirpParams::fromConfig(single);
    // A sweep ends on its last sample (t = T, 2T) and the next one starts after it.
    EXPECT_NEAR(xr[2000], once.at(2.0), 1e-15);
    EXPECT_NEAR(xr[4000], once.at(2.0), 1e-12);
    for (size_t k = 1; k < 2000; k += 7) {
        EXPECT_NEAR(xr[k], once.at(t[k]), 1e-15);
        EXPECT_NEAR(xr[k + 2000], xr[k], 1e-12) << k;  // the second sweep is the first again
        EXPECT_NEAR(xr[k + 4000], xr[k], 1e-12) << k;
    }
}

TEST(RunApi, WindowsHoldTheCriteriaOfTheirRows) {
    const RunResult r = Case::chirp(windowedConfig(3, true)).run();
    ASSERT_EQ(r.status, RunStatus::Ok);
    const auto& windows = r.metrics.json().at("windows");
    ASSERT_EQ(windows.size(), 3u);  // the run's last sample alone is no window
    const std::vector<double> xm = r.series().get("x_table"), xd = r.series().get("x_ref");
    for (size_t w = 0; w < 3; ++w) {
        const auto& o = windows[w];
        const auto m = slice(xm, 2000 * w, 2000), d = slice(xd, 2000 * w, 2000);
        std::vector<double> e(m.size());
        double peak = 0, peakRef = 0;
        for (size_t i = 0; i < m.size(); ++i) {
            e[i] = m[i] - d[i];
            peak = std::max(peak, std::abs(e[i]));
            peakRef = std::max(peakRef, std::abs(d[i]));
        }
        EXPECT_EQ(o.at("samples").get<long>(), 2000);
        EXPECT_NEAR(o.at("t_start_s").get<double>(), 2.0 * double(w), 1e-12);
        EXPECT_NEAR(o.at("t_end_s").get<double>(), 2.0 * double(w) + 1.999, 1e-12);
        EXPECT_NEAR(o.at("J2_nrms_percent").get<double>(), nrmsByHand(m, d), 1e-9);
        EXPECT_NEAR(o.at("J3_peak_percent").get<double>(), 100.0 * peak / peakRef, 1e-9);
        EXPECT_DOUBLE_EQ(o.at("J1_delay_ms").get<double>(), delayJ1(m, d, 1e-3, 0.25));
        EXPECT_NEAR(o.at("mean_x_table_m").get<double>(), meanByHand(m), 1e-15);
        EXPECT_NEAR(o.at("mean_error_m").get<double>(), meanByHand(e), 1e-15);
    }
    // Each sweep starts from rest only the first time: the later windows
    // differ from the first (the table carries the end of the last sweep in).
    EXPECT_NE(windows[0].at("J2_nrms_percent").get<double>(), windows[1].at("J2_nrms_percent").get<double>());
}

TEST(RunApi, WithoutTheSeriesInMemoryTheWindowsAndTheFileAreTheSame) {
    const std::string kept = tempDir("kept"), dropped = tempDir("dropped");
    const RunResult a = Case::chirp(windowedConfig(3, true)).run(RunOutput{kept});
    const RunResult b = Case::chirp(windowedConfig(3, false)).run(RunOutput{dropped});
    ASSERT_EQ(b.status, RunStatus::Ok);
    EXPECT_EQ(b.series().rows(), 0u);  // nothing held after the run
    EXPECT_EQ(b.metrics.json().at("samples").get<long>(), 6001);
    EXPECT_EQ(slurp(kept + "/timeseries.csv"), slurp(dropped + "/timeseries.csv"));  // every row streamed
    EXPECT_EQ(a.metrics.json().at("windows"), b.metrics.json().at("windows"));
    // The whole run's J2 merged from the windows' moments = the whole series'.
    const std::vector<double> xm = a.series().get("x_table"), xd = a.series().get("x_ref");
    EXPECT_NEAR(b.metrics.json().at("J2_nrms_percent").get<double>(), nrmsByHand(xm, xd), 1e-9);
    for (const char* key : {"J3_peak_percent", "max_abs_x_ref", "max_abs_x_table", "max_abs_p_load"})
        EXPECT_EQ(b.metrics.json().at(key).get<double>(), a.metrics.json().at(key).get<double>()) << key;
    for (const char* key : {"J1_delay_ms", "FEI", "tracking_indicator_m2"})
        EXPECT_FALSE(b.metrics.json().contains(key)) << key;
    fs::remove_all(kept);
    fs::remove_all(dropped);
}

TEST(RunApi, WindowKeysRefuseWhatTheyCannotDo) {
    const auto keyOf = [](const Config& cfg, bool vbi) {
        try {
            if (vbi)
                Case::vbi(cfg, true);
            else
                Case::chirp(cfg);
        } catch (const ConfigError& e) {
            return e.key();
        }
        return std::string("(accepted)");
    };
    Config vbi = baseConfig();
    vbi.set("metrics.window", "5");
    EXPECT_EQ(keyOf(vbi, true), "(accepted)");
    vbi.set("metrics.keep_series", "off");
    EXPECT_EQ(keyOf(vbi, true), "metrics.keep_series");  // the comparison needs the whole run
    Config shortWindow = baseConfig();
    shortWindow.set("metrics.window", "0.4");  // under 2 x metrics.max_lag
    EXPECT_EQ(keyOf(shortWindow, false), "metrics.window");
    Config noWindow = baseConfig();
    noWindow.set("metrics.keep_series", "off");
    EXPECT_EQ(keyOf(noWindow, false), "metrics.keep_series");
    Config zeroRepeat = baseConfig();
    EXPECT_THROW(zeroRepeat.set("chirp.repeat", "0"), ConfigError);
}

TEST(RunApi, AVehicleBridgeRunWithoutItsSeriesHasTheSamePeaks) {
    Config cfg = baseConfig();
    cfg.set("metrics.window", "1");
    const RunResult a = Case::vbi(cfg).run();
    cfg.set("metrics.keep_series", "off");
    const RunResult b = Case::vbi(cfg).run();
    ASSERT_EQ(a.status, RunStatus::Ok);
    ASSERT_EQ(b.status, RunStatus::Ok);
    EXPECT_EQ(b.series().rows(), 0u);
    EXPECT_EQ(b.metrics.json().at("samples"), a.metrics.json().at("samples"));
    for (const char* key : {"max_midspan_deflection_m", "max_carbody_acceleration_m_s2", "max_abs_x_table",
                            "max_F_I_N", "windows"})
        EXPECT_EQ(b.metrics.json().at(key), a.metrics.json().at(key)) << key;
    // Each window's peak is that of its rows (1 s = 1000 samples each).
    const std::vector<double> x = a.series().get("x_table");
    const auto& windows = a.metrics.json().at("windows");
    ASSERT_GE(windows.size(), 2u);
    for (size_t w = 0; w < windows.size(); ++w) {
        const size_t n = windows[w].at("samples").get<size_t>();
        double peak = 0;
        for (size_t i = 1000 * w; i < 1000 * w + n; ++i) peak = std::max(peak, std::abs(x[i]));
        EXPECT_EQ(windows[w].at("max_abs_x_table_m").get<double>(), peak) << w;
    }
}
