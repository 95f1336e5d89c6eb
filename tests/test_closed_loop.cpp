// Closed loop on the nonlinear plant (Eq. 13 + recumbent vehicle, Eigen
// reference engine) with the 0.1-5 Hz, 20 s chirp: the ordering claimed by
// the paper's Fig. 6 (drc tracks better than the outer loop alone, which
// tracks better than the table's own loop) and the DOB baseline. The
// numbers are printed for the record; assertions are on orderings and
// ratios, never on timing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "TestSupport.h"
#include "apps/engines/Engines.h"
#include "apps/runs/AllParameters.h"
#include "controllers/Controller.h"
#include "controllers/loop/SampledLoop.h"
#include "models/FrequencyMetrics.h"
#include "models/Metrics.h"

using namespace vrths;

namespace {

struct ChirpTracking {
    double J1 = 0, J2 = 0, J3 = 0;  // [ms], [%], [%]
    FrequencyEvaluation fei;
    double ti = 0;  // [m^2]
    long saturated = 0;
    RunStatus status = RunStatus::Ok;
    TimeSeries series;
};

/// processNoise "": the default kalman.process_noise_rms (2e-5 m, trusts the
/// bare-table model as the paper's design); "1e-4": the robust variant.
ChirpTracking runChirp(const std::string& controller, bool specimen, bool noise,
                       const std::string& processNoise) {
    declareAllParameters();
    Config cfg;
    if (!processNoise.empty()) cfg.set("kalman.process_noise_rms", processNoise);
    cfg.set("engine", "reference");
    cfg.set("specimen", specimen ? "on" : "off");
    cfg.set("sensors.noise", noise ? "on" : "off");
    const PlantParams plant = PlantParams::fromConfig(cfg);
    const ChirpParams chirp = ChirpParams::fromConfig(cfg);
    const EngineParams engine = EngineParams::fromConfig(cfg);
    const ControllerContext ctx = controllerContext(controller, cfg, engine.samplePeriod());
    auto c = ControllerRegistry::instance().create(controller, ctx);
    test::TimeFunctionReference reference([&chirp](double t) { return chirp.at(t); });
    SampledLoop loop(*c, reference, SensorParams::fromConfig(cfg), (unsigned long)cfg.getInt("run.seed"),
                     plant.vehicle.massNames());
    const EngineStats stats = runEngine(engine, plant, loop, std::lround(chirp.duration * engine.rateHz));
    ChirpTracking r;
    r.status = stats.status;
    r.series = loop.series();
    const auto xm = r.series.get("x_table"), xd = r.series.get("x_ref");
    r.J1 = delayJ1(xm, xd, ctx.Ts, cfg.getReal("metrics.max_lag"));
    r.J2 = nrmsJ2(xm, xd);
    r.J3 = peakJ3(xm, xd);
    r.fei = frequencyEvaluationIndex(xm, xd, ctx.Ts);
    r.ti = trackingIndicator(xm, xd);
    r.saturated = loop.valveSaturatedSamples();
    return r;
}

/// All runs once (16 runs of 20 s, about 1 s in total), cached.
const ChirpTracking& result(const std::string& controller, bool specimen, bool noise,
                            const std::string& processNoise = "") {
    static std::map<std::string, ChirpTracking> cache;
    const std::string key =
        controller + (specimen ? "/on" : "/off") + (noise ? "/noise" : "/clean") + "/" + processNoise;
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, runChirp(controller, specimen, noise, processNoise)).first;
    return it->second;
}

}  // namespace

TEST(ClosedLoop, PrintsTheMetricsTable) {
    std::printf("%-6s %-8s %-5s %8s %8s %8s %7s %8s %8s %10s\n", "ctrl", "specimen", "noise", "J1[ms]",
                "J2[%]", "J3[%]", "A0", "phi[deg]", "FEId[ms]", "TI[m^2]");
    for (const char* c : {"none", "outer", "drc", "dob"})
        for (bool sp : {false, true})
            for (bool n : {false, true}) {
                const ChirpTracking& r = result(c, sp, n);
                EXPECT_EQ(r.status, RunStatus::Ok) << c;
                EXPECT_EQ(r.saturated, 0) << c;
                std::printf("%-6s %-8s %-5s %8.2f %8.2f %8.2f %7.4f %8.2f %8.2f %10.3e\n", c,
                            sp ? "on" : "off", n ? "on" : "off", r.J1, r.J2, r.J3, r.fei.amplitude,
                            r.fei.phaseDeg, r.fei.delayMs, r.ti);
            }
}

TEST(ClosedLoop, OuterTracksTheBareTableChirpMuchBetterThanNone) {
    for (bool noise : {false, true}) {
        const ChirpTracking& none = result("none", false, noise);
        const ChirpTracking& outer = result("outer", false, noise);
        EXPECT_LT(outer.J2, 0.3 * none.J2) << "noise " << noise;
        EXPECT_LT(outer.J1, 0.3 * none.J1);
        EXPECT_LT(outer.J3, 0.3 * none.J3);
        EXPECT_LT(std::abs(outer.fei.amplitude - 1.0), std::abs(none.fei.amplitude - 1.0));
        EXPECT_LT(outer.ti, none.ti);
    }
}

TEST(ClosedLoop, WithSpecimenDrcBeatsOuterWhichBeatsNone) {  // the paper's Fig. 6 claim
    // Defaults: the outer loop and its Kalman filter are designed for the
    // bare table (as in the paper), so the specimen distorts `outer` and the
    // compensator restores the tracking.
    for (bool noise : {false, true}) {
        const ChirpTracking& none = result("none", true, noise);
        const ChirpTracking& outer = result("outer", true, noise);
        const ChirpTracking& drc = result("drc", true, noise);
        EXPECT_LT(drc.J2, 0.5 * outer.J2) << "noise " << noise;
        EXPECT_LT(outer.J2, 0.5 * none.J2) << "noise " << noise;
        EXPECT_LT(drc.J3, outer.J3);
        EXPECT_LT(drc.J1, outer.J1);
        // The compensated table with the specimen tracks at least as well as
        // the bare table under the outer loop (docs/MODEL.md section 5).
        EXPECT_LT(drc.J2, 1.05 * result("outer", false, noise).J2) << "noise " << noise;
        // the paper's claim: within 25 % of outer on the bare table
        EXPECT_NEAR(drc.J2, result("outer", false, noise).J2, 0.25 * result("outer", false, noise).J2);
    }
}

TEST(ClosedLoop, RobustKalmanVariantKeepsTheOrdering) {
    // kalman.process_noise_rms = 1e-4: x_hat'' follows the accelerometer, so
    // `outer` itself copes with the specimen; drc keeps an edge and behaves
    // like the bare table under the outer loop.
    for (bool noise : {false, true}) {
        const ChirpTracking& outer = result("outer", true, noise, "1e-4");
        const ChirpTracking& drc = result("drc", true, noise, "1e-4");
        EXPECT_LT(drc.J2, 0.9 * outer.J2) << "noise " << noise;
        EXPECT_LT(outer.J2, 0.5 * result("none", true, noise).J2) << "noise " << noise;
        EXPECT_NEAR(drc.J2, result("outer", false, noise, "1e-4").J2, 0.05 * drc.J2);
    }
}

TEST(ClosedLoop, DobMatchesOuterOnTheBareTableAndHelpsWithTheSpecimen) {
    for (bool noise : {false, true}) {
        // With the robust filter Q (P_n^-1 P - 1) is small on the bare table.
        const ChirpTracking& outerBare = result("outer", false, noise, "1e-4");
        const ChirpTracking& dobBare = result("dob", false, noise, "1e-4");
        EXPECT_NEAR(dobBare.J2, outerBare.J2, 0.05 * outerBare.J2) << "noise " << noise;
        EXPECT_LT(result("dob", true, noise, "1e-4").J2, result("outer", true, noise, "1e-4").J2);
        // With the defaults the DOB also rejects most of the specimen's effect.
        EXPECT_LT(result("dob", true, noise).J2, 0.6 * result("outer", true, noise).J2) << "noise " << noise;
    }
}

TEST(ClosedLoop, NoiseChangesTheTrackingOnlyALittle) {
    for (const char* c : {"outer", "drc", "dob"})
        EXPECT_NEAR(result(c, true, true).J2, result(c, true, false).J2, 0.02 * result(c, true, false).J2)
            << c;
}

TEST(ClosedLoop, ControllerSignalsAreRecorded) {
    const TimeSeries& drc = result("drc", true, true).series;
    for (const char* col : {"u_r", "d_e", "F_L"}) EXPECT_GE(drc.column(col), 0) << col;
    const TimeSeries& outer = result("outer", true, true).series;
    for (const char* col : {"u_r", "xhat_x", "xhat_v", "xhat_a"}) EXPECT_GE(outer.column(col), 0) << col;
    const TimeSeries& dob = result("dob", true, true).series;
    for (const char* col : {"u_c", "d_hat"}) EXPECT_GE(dob.column(col), 0) << col;
    // The Kalman estimate follows the true platen displacement to within a
    // few percent of the 5 mm amplitude even with the specimen on (its model
    // is the bare table's: the largest error, ~2.5 %, is at the top of the chirp).
    // (With the default filter, which trusts that model, the estimate is
    // worse: that is the distortion drc removes.)
    const auto x = result("outer", true, false, "1e-4").series.get("x_table");
    const auto xh = result("outer", true, false, "1e-4").series.get("xhat_x");
    double e = 0;
    for (size_t i = 0; i < x.size(); ++i) e = std::max(e, std::abs(x[i] - xh[i]));
    EXPECT_LT(e, 0.04 * 5e-3);
}
