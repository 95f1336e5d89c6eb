// The RTHS benchmark's plant (actuator.model = benchmark) and its spring
// specimen (docs/MODEL.md section 17) on both engines: the Simbody plant
// (forces/BenchmarkActuator, the spring's anchor as Simbody's own mobility
// spring and damper) against the Eigen reference model (its RK4 with 40
// substeps per sample) on the chirp, as `vrths chirp --actuator.model
// benchmark --specimen spring --controller none` runs it (noise off); and
// either actuator with the other specimen (Eq. 13 with the spring, the
// benchmark's actuator with the quarter vehicle) likewise.
#include <gtest/gtest.h>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Run.h"

using namespace vrths;
using namespace vrths::test;

namespace {

/// The chirp of `duration` s with `controller` on `engine`, the keys of `more` set.
TimeSeries chirpOn(const std::string& engine, const std::vector<std::pair<std::string, std::string>>& more,
                   const std::string& accuracy) {
    declareAllParameters();
    Config cfg;
    cfg.set("controller", "none");
    cfg.set("sensors.noise", "off");
    cfg.set("engine", engine);
    cfg.set("simbody.accuracy", accuracy);
    cfg.set("reference.substeps", "40");
    cfg.set("chirp.duration", "4");
    cfg.set("chirp.f1", "20");
    for (const auto& [key, value] : more) cfg.set(key, value);
    return Case::chirp(cfg).run().series();
}

/// max |Simbody - Eigen| of a column over the Eigen run's peak of it.
/// (simbody.accuracy 1e-8 unless given).
std::vector<double> engineGaps(const std::vector<std::pair<std::string, std::string>>& keys,
                               const std::vector<const char*>& columns,
                               const std::string& accuracy = "1e-8") {
    const TimeSeries a = chirpOn("reference", keys, accuracy), b = chirpOn("simbody", keys, accuracy);
    std::vector<double> gaps;
    for (const char* column : columns) {
        gaps.push_back(maxAbsDiff(a.get(column), b.get(column)) / peakOf(a.get(column)));
        std::printf("%s: Simbody vs Eigen %.3g of the peak\n", column, gaps.back());
    }
    return gaps;
}

}  // namespace

TEST(BenchmarkEngines, SimbodyAndEigenAgreeOnTheBenchmarkPlantsChirp) {
    // Measured: x 1.6e-9, F 6.3e-9 of their peaks (Simbody at 1e-10; the
    // Eigen RK4 moves 2e-10 from 40 to 400 substeps).
    const std::vector<double> gaps = engineGaps({{"actuator.model", "benchmark"}, {"specimen", "spring"}},
                                                {"x_table", "F_actuator"}, "1e-10");
    EXPECT_LT(gaps[0], 1e-8);
    EXPECT_LT(gaps[1], 3e-8);
}

TEST(BenchmarkEngines, SimbodyAndEigenAgreeWithTheForceLimitOn) {
    // A limit of 800 N binds on this chirp (its force peaks near 6 kN); a
    // force at its limit counts as a clamped valve, whose interlock is off
    // here, as is the velocity's (G_a's state winds up at the limit). The
    // clip's kinks cost the fixed-step RK4 accuracy (2e-5 of x's peak at 40
    // substeps against 400), so 400 here; measured: x 6.7e-8, F 8.2e-7 of
    // their peaks with Simbody at 1e-11.
    const std::vector<double> gaps = engineGaps({{"actuator.model", "benchmark"},
                                                 {"specimen", "spring"},
                                                 {"benchmark.force_limit", "800"},
                                                 {"chirp.duration", "1"},
                                                 {"reference.substeps", "400"},
                                                 {"limits.valve_saturation_samples", "0"},
                                                 {"limits.velocity", "0"}},
                                                {"x_table", "F_actuator", "valve_saturated"}, "1e-10");
    EXPECT_LT(gaps[0], 1e-6);
    EXPECT_LT(gaps[1], 1e-5);
    EXPECT_EQ(gaps[2], 0);  // the same samples at the limit
}

TEST(BenchmarkEngines, Eq13DrivesTheSpringAndTheBenchmarkTheQuarterVehicle) {
    EXPECT_LT(engineGaps({{"specimen", "spring"}}, {"x_table"})[0], 1e-5);
    // The benchmark's valve loop, tuned for the spring, is unstable with the
    // quarter vehicle's 5.4 t and no spring to the ground (docs/MODEL.md
    // section 17.3): 1 s of it, the interlocks off, both engines alike.
    const std::vector<double> quarter = engineGaps({{"actuator.model", "benchmark"},
                                                    {"chirp.duration", "1"},
                                                    {"limits.velocity", "0"},
                                                    {"limits.tracking_error", "0"},
                                                    {"limits.specimen_acceleration", "0"},
                                                    {"limits.force", "0"},
                                                    {"limits.stroke", "0"}},
                                                   {"x_table", "x_carbody"});
    EXPECT_LT(quarter[0], 1e-5);
    EXPECT_LT(quarter[1], 1e-5);
}
