// The seismic case with an ideal actuator (apps/runs/Seismic.h): the
// partition reproduces the reference structure but for the force's hold and
// the benchmark's one-sample delay (docs/MODEL.md section 18).
#include <gtest/gtest.h>

#include <cmath>

#include "apps/runs/Seismic.h"
#include "bridge/SeismicFrame.h"

using namespace vrths;

TEST(SeismicRun, IdealActuatorReproducesTheReferenceButForTheForcesDelay) {
    const SeismicParams params;  // El Centro x 0.4, case 1
    const SeismicRun now = runIdealSeismic(params, {4096, 0}), delayed = runIdealSeismic(params, {4096, 1});
    ASSERT_EQ(now.series.rows(), size_t(std::floor(benchmarkRecord("el-centro").duration() * 4096)) + 1);
    // x_m is the target exactly: J1-J3 vanish.
    for (const SeismicRun* r : {&now, &delayed})
        for (int j = 0; j < 3; ++j) EXPECT_EQ(r->J[size_t(j)], 0.0) << j;
    // The force held over a sample lags it by half a sample on average: J4-J9
    // 0.32-0.61 %; the benchmark's Unit Delay adds one more, 1.5 samples in
    // all, and the errors triple (measured: J4 1.79 %, J5 0.96 %, J6 1.80 %,
    // J7 1.81 %, J8 0.96 %, J9 0.96 %).
    for (int j = 3; j < 9; ++j) {
        EXPECT_LT(now.J[size_t(j)], 1.0) << "J" << j + 1;
        EXPECT_NEAR(delayed.J[size_t(j)] / now.J[size_t(j)], 3.0, 0.15) << "J" << j + 1;
        EXPECT_LT(delayed.J[size_t(j)], 2.0) << "J" << j + 1;
    }
}

TEST(SeismicRun, MetricsHoldTheNineCriteria) {
    const SeismicParams params;
    const SeismicRunOptions options;
    const SeismicRun r = runIdealSeismic(params, options);
    const JsonObject metrics = seismicMetricsJson(r, params, options);
    const auto& m = metrics.json();
    for (int j = 1; j <= 9; ++j)
        EXPECT_EQ(m["benchmark"]["J" + std::to_string(j)].get<double>(), r.J[size_t(j - 1)]);
    EXPECT_EQ(m["seismic"]["actuator"], "ideal");
    EXPECT_EQ(m["seismic"]["force_delay_samples"], 1);
    EXPECT_GT(m["peak_x_ref_3"].get<double>(), m["peak_x_ref_1"].get<double>());
}
