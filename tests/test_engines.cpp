// The two engines against each other (Simbody multibody plant vs the Eigen
// reference model) and the sampled loop's timing and noise contract.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"

using namespace vrths;
using namespace vrths::test;

// Tolerances that make it true: Simbody RK-Merson at simbody.accuracy 1e-7
// (p_L error weight 1/p_s), reference RK4 with 10 substeps per 1 ms sample.
// Measured agreement is ~1e-7 of the peak; asserted 1e-5. (At the defaults,
// 3e-6 and 4 substeps, the displacements still agree to ~4e-7.)
TEST(Engines, SimbodyAndReferenceAgreeOnChirpWithSpecimen) {
    const PlantParams plant;  // Tab. 1, Tab. 2, specimen on
    const ChirpParams chirp;  // 0.1-5 Hz, 20 s, 5 mm
    const long last = std::lround(chirp.duration * 1000.0);
    const auto ref = [&](double t) { return chirp.at(t); };
    EngineParams simbody = engineNamed("simbody"), reference = engineNamed("reference");
    simbody.accuracy = 1e-7;
    reference.substeps = 10;
    const EngineRun a = runOpenLoop(plant, simbody, ref, last);
    const EngineRun b = runOpenLoop(plant, reference, ref, last);
    ASSERT_EQ(a.stats.status, RunStatus::Ok) << a.stats.message;
    ASSERT_EQ(b.stats.status, RunStatus::Ok) << b.stats.message;
    ASSERT_EQ(a.series.rows(), size_t(last + 1));
    ASSERT_EQ(b.series.rows(), size_t(last + 1));
    for (const char* col : {"x_table", "x_bogie", "x_carbody"}) {
        const auto xa = a.series.get(col), xb = b.series.get(col);
        const double peak = peakOf(xb);
        EXPECT_GT(peak, 1e-3) << col;  // the run actually moved
        EXPECT_LT(maxAbsDiff(xa, xb), 1e-5 * peak) << col;
    }
    // Pressure too (its scale is p_s): 1e-5 of its peak.
    EXPECT_LT(maxAbsDiff(a.series.get("p_load"), b.series.get("p_load")),
              1e-5 * peakOf(b.series.get("p_load")));
}

TEST(Engines, SamplesAreAtMultiplesOfThePeriodStartingAtZero) {
    for (const char* engine : {"simbody", "reference"}) {
        EngineParams e = engineNamed(engine);
        e.rateHz = 2048;
        const EngineRun r = runOpenLoop(
            PlantParams{}, e, [](double t) { return 1e-3 * t; }, 100);
        ASSERT_EQ(r.series.rows(), 101u) << engine;
        const auto t = r.series.get("t"), u = r.series.get("u_cmd");
        for (size_t k = 0; k < t.size(); ++k) {
            EXPECT_DOUBLE_EQ(t[k], double(k) / 2048.0) << engine;
            EXPECT_DOUBLE_EQ(u[k], 1e-3 * t[k]) << engine;  // u[k] uses x_r[k]: no extra delay
        }
    }
}

TEST(Engines, CommandIsHeldBetweenSamples) {
    // A command that alternates +-u0 each sample: under a zero-order hold the
    // engines see the same piecewise-constant input; Simbody's event-driven
    // hold and the reference's per-sample hold give the same platen motion.
    auto alternating = [](double t) { return (std::lround(t * 1000.0) % 2 ? 1.0 : -1.0) * 1e-3; };
    const EngineRun a = runOpenLoop(PlantParams{}, engineNamed("simbody"), alternating, 200);
    const EngineRun b = runOpenLoop(PlantParams{}, engineNamed("reference"), alternating, 200);
    const auto xa = a.series.get("x_table"), xb = b.series.get("x_table");
    EXPECT_GT(peakOf(xb), 1e-7);
    EXPECT_LT(maxAbsDiff(xa, xb), 1e-5 * peakOf(xb));
}

TEST(Engines, SensorNoiseIsSeededWithConfiguredRms) {
    SensorParams s;
    s.noise = true;
    const auto ref = [](double t) { return 1e-3 * std::sin(10 * t); };
    const EngineRun a = runOpenLoop(PlantParams{}, engineNamed("reference"), ref, 20000, s, 7);
    const EngineRun b = runOpenLoop(PlantParams{}, engineNamed("reference"), ref, 20000, s, 7);
    const EngineRun c = runOpenLoop(PlantParams{}, engineNamed("reference"), ref, 20000, s, 8);
    EXPECT_EQ(a.series.get("x_table_meas"), b.series.get("x_table_meas"));
    EXPECT_NE(a.series.get("x_table_meas"), c.series.get("x_table_meas"));
    // noise = measured - true; its RMS within 3 % of the setting (20001 draws)
    auto rms = [&](const char* meas, const char* truth) {
        const auto m = a.series.get(meas), t = a.series.get(truth);
        double sum = 0;
        for (size_t i = 0; i < m.size(); ++i) sum += (m[i] - t[i]) * (m[i] - t[i]);
        return std::sqrt(sum / double(m.size()));
    };
    EXPECT_NEAR(rms("x_table_meas", "x_table"), s.displacementRms, 0.03 * s.displacementRms);
    EXPECT_NEAR(rms("a_table_meas", "a_table"), s.accelerationRms, 0.03 * s.accelerationRms);
    EXPECT_NEAR(rms("F_actuator_meas", "F_actuator"), s.forceRms, 0.03 * s.forceRms);
    EXPECT_NEAR(rms("a_carbody_meas", "a_carbody"), s.accelerationRms, 0.03 * s.accelerationRms);
    // The `none` controller ignores measurements: noise must not move the plant.
    const EngineRun quiet = runOpenLoop(PlantParams{}, engineNamed("reference"), ref, 20000);
    EXPECT_EQ(a.series.get("x_table"), quiet.series.get("x_table"));
}

// sensors.noise_streams = shared (the benchmark's diagram: one seed for
// both noise blocks): each sample's load-cell noise is sigma_F / sigma_x
// times its LVDT noise; the x, a and masses' noise are those of the
// independent draws (the stream advances alike, SampledLoop.h), F's not.
TEST(Engines, SharedNoiseStreamsScaleTheDisplacementNoiseIntoTheForceNoise) {
    SensorParams independent;
    independent.displacementRms = 1.6e-5;
    independent.forceRms = 2.18;
    SensorParams shared = independent;
    shared.streams = NoiseStreams::Shared;
    const double ratio = shared.forceRms / shared.displacementRms;
    const auto ref = [](double t) { return 1e-3 * std::sin(10 * t); };
    const EngineRun a = runOpenLoop(PlantParams{}, engineNamed("reference"), ref, 2000, independent, 7);
    const EngineRun b = runOpenLoop(PlantParams{}, engineNamed("reference"), ref, 2000, shared, 7);
    const auto noise = [](const EngineRun& r, const char* column) {
        const auto m = r.series.get(std::string(column) + "_meas"), t = r.series.get(column);
        std::vector<double> n(m.size());
        for (size_t i = 0; i < m.size(); ++i) n[i] = m[i] - t[i];
        return n;
    };
    // The open loop (controller none) moves the plant alike in both.
    ASSERT_EQ(a.series.get("F_actuator"), b.series.get("F_actuator"));
    const auto xa = noise(a, "x_table"), xb = noise(b, "x_table");
    const auto fa = noise(a, "F_actuator"), fb = noise(b, "F_actuator");
    ASSERT_EQ(xb.size(), 2001u);
    size_t copies = 0;
    double sxf = 0, sxx = 0, sff = 0;
    for (size_t i = 0; i < xb.size(); ++i) {
        EXPECT_EQ(xa[i], xb[i]) << i;
        // to the rounding of F + noise (|F| ~ 1e4 N) and of x + noise
        if (std::abs(fb[i] - ratio * xb[i]) <= 1e-9 * (std::abs(b.series.get("F_actuator")[i]) + 1.0))
            ++copies;
        sxf += xa[i] * fa[i];
        sxx += xa[i] * xa[i];
        sff += fa[i] * fa[i];
    }
    EXPECT_EQ(copies, xb.size());
    // Independent: the force noise is no copy (correlation ~ 1/sqrt(2001)).
    EXPECT_LT(std::abs(sxf) / std::sqrt(sxx * sff), 0.1);
    EXPECT_EQ(noise(a, "a_table"), noise(b, "a_table"));
    EXPECT_EQ(noise(a, "a_carbody"), noise(b, "a_carbody"));

    // The car's tables (measureTable) draw the same way.
    TableSample table;
    table.x_table = 0.01;
    table.F_actuator = 500.0;
    SensorModel one(shared, 3), other(independent, 3);
    for (int k = 0; k < 100; ++k) {
        Measurement y, z;
        one.measureTable(k * 1e-3, table, y);
        other.measureTable(k * 1e-3, table, z);
        EXPECT_EQ(y.x_table, z.x_table);
        EXPECT_EQ(y.a_table, z.a_table);
        EXPECT_NEAR(y.F_actuator - table.F_actuator, ratio * (y.x_table - table.x_table), 1e-9);
        EXPECT_GT(std::abs(z.F_actuator - table.F_actuator - ratio * (z.x_table - table.x_table)), 1e-9);
    }
}

// The default accuracy (simbody.accuracy 3e-6, chosen for speed:
// RK-Merson takes one step per 1 ms sample on this run) keeps the 20 s drc
// chirp within 1e-4 of its peak of a run at tight accuracy (1e-9); measured
// 5.3e-6. (The alternating-command test above bounds it from the other side:
// its error grows with the accuracy and passes 1e-5 of the peak up to ~3.3e-6.)
TEST(Engines, DefaultAccuracyIsWithin1e4OfATightRun) {
    declareAllParameters();
    Config cfg;
    cfg.set("sensors.noise", "off");
    const PlantParams plant = PlantParams::fromConfig(cfg);
    const ChirpParams chirp = ChirpParams::fromConfig(cfg);
    auto run = [&](double accuracy) {
        const ControllerContext ctx = controllerContext("drc", cfg, 1e-3);
        auto c = ControllerRegistry::instance().create("drc", ctx);
        TimeFunctionReference ref([&chirp](double t) { return chirp.at(t); });
        SampledLoop loop(*c, ref, SensorParams::fromConfig(cfg), 1, plant.vehicle.massNames());
        EngineParams e = EngineParams::fromConfig(cfg);
        e.accuracy = accuracy;
        EXPECT_EQ(runEngine(e, plant, loop, 20000).status, RunStatus::Ok);
        return loop.series().get("x_table");
    };
    const auto loose = run(EngineParams().accuracy), tight = run(1e-9);
    EXPECT_EQ(EngineParams().accuracy, EngineParams::fromConfig(cfg).accuracy);  // the default is what runs
    EXPECT_LT(maxAbsDiff(loose, tight), 1e-4 * peakOf(tight));
    EXPECT_GT(maxAbsDiff(loose, tight), 0.0);  // they are different runs
}
