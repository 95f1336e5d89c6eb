// The seismic case with an ideal actuator (apps/runs/Seismic.h): the
// partition reproduces the reference structure but for the force's hold and
// the benchmark's one-sample delay (docs/MODEL.md section 18).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Seismic.h"
#include "bridge/SeismicFrame.h"

using namespace vrths;
using namespace vrths::test;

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

TEST(SeismicRun, SubstructureFedTheIdealRunsReadingsStepsAsTheIdealRun) {
    // The loop's reference source, given at each sample the readings of the
    // ideal run (x_m = x_n, its specimen force), must reproduce that run's
    // frames and criteria exactly: the same timing (force measured at t_k,
    // used from t_k+1; a_g(t_k) held), whatever plant produced the readings.
    const SeismicParams params;
    const SeismicRun ideal = runIdealSeismic(params, {4096, 1});
    SeismicSubstructure sub(params.frame(), params.groundMotion(), ideal.Ts, 1);
    const std::vector<double> xm = ideal.series.get("x_m"), fe = ideal.series.get("f_e"),
                              target = ideal.series.get("x_target");
    double worst = 0;
    for (size_t k = 0; k < xm.size(); ++k) {
        Measurement y;
        y.t = double(k) * ideal.Ts;
        y.x_table = xm[k];
        y.F_actuator = fe[k];
        const double xr = sub.reference(long(k), y.t, y);
        worst = std::max(worst, std::abs(xr - target[k]));
    }
    EXPECT_EQ(worst, 0.0);
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(sub.substructureFloors()[i], ideal.series.get("x_n_" + std::to_string(i + 1))) << i;
        EXPECT_EQ(sub.referenceFloors()[i], ideal.series.get("x_ref_" + std::to_string(i + 1))) << i;
    }
    const BenchmarkCriteria J =
        benchmarkCriteria(sub.measured(), sub.substructureFloors(), sub.referenceFloors(), ideal.Ts);
    for (size_t j = 0; j < 9; ++j) EXPECT_EQ(J[j], ideal.J[j]) << "J" << j + 1;
}

namespace {

/// The first `seconds` of El Centro (unscaled) as a record file; its path.
std::string shortElCentro(double seconds) {
    const GroundMotion g = benchmarkRecord("el-centro");
    const std::string path = testing::TempDir() + "/vrths_seismic_short.csv";
    std::ofstream f(path);
    f.precision(17);
    f << "t,a_g\n";
    for (size_t i = 0; i < g.t.size() && g.t[i] <= seconds; ++i) f << g.t[i] << "," << g.a[i] << "\n";
    return path;
}

/// `vrths seismic`'s configuration (its defaults: pi-lead, benchmark plant,
/// spring, 4096 Hz, the benchmark's noise) on `engine`, the keys of `more` set.
Config seismicConfig(const std::string& engine,
                     const std::vector<std::pair<std::string, std::string>>& more) {
    declareAllParameters();
    Config cfg = withSeismicDefaults(Config(), {});
    cfg.set("engine", engine);
    cfg.set("seismic.record", "file");
    cfg.set("seismic.file", shortElCentro(6.0));
    for (const auto& [key, value] : more) cfg.set(key, value);
    return cfg;
}

}  // namespace

TEST(SeismicRun, LoopOnTheBenchmarkPlantAgreesOnBothEnginesAndReportsItsCriteria) {
    // The first 6 s of El Centro x 0.4 (its strong part) with pi-lead on the
    // benchmark's actuator and spring, noise and converters on (seeded: the
    // same draws on both engines).
    const std::vector<std::pair<std::string, std::string>> keys = {{"simbody.accuracy", "1e-9"},
                                                                   {"reference.substeps", "8"}};
    const SeismicLoopRun a = runSeismicLoop(seismicConfig("reference", keys), RunOutput{});
    const SeismicLoopRun b = runSeismicLoop(seismicConfig("simbody", keys), RunOutput{});
    ASSERT_EQ(a.result.status, RunStatus::Ok) << a.result.message;
    ASSERT_EQ(b.result.status, RunStatus::Ok) << b.result.message;
    const TimeSeries &ta = a.result.series(), &tb = b.result.series();
    ASSERT_EQ(ta.rows(), size_t(std::lround(6.0 * 4096)) + 1);
    // The target is the substructure's floor 1, recorded beside it.
    EXPECT_EQ(ta.get("x_ref"), ta.get("x_n_1"));
    for (const char* column : {"x_table", "F_actuator", "x_n_1", "x_ref_3"}) {
        const double gap = maxAbsDiff(ta.get(column), tb.get(column)) / peakOf(ta.get(column));
        std::printf("%s: Simbody vs Eigen %.3g of the peak\n", column, gap);
        EXPECT_LT(gap, 1e-6) << column;  // measured: 2.9e-8 (x_table), 9.9e-8 (F_actuator)
    }
    // J2, J3 recomputed from the recorded columns: x_m the sensor's reading
    // before the A/D (the benchmark's X_m), x_n the target.
    const std::vector<double> xm = ta.get("x_table_meas"), xn = ta.get("x_ref");
    std::vector<double> e(xm.size());
    double peakE = 0, peakN = 0;
    for (size_t k = 0; k < xm.size(); ++k) {
        e[k] = xm[k] - xn[k];
        peakE = std::max(peakE, std::abs(e[k]));
        peakN = std::max(peakN, std::abs(xn[k]));
    }
    const auto sd = [](const std::vector<double>& v) {
        double m = 0, s2 = 0;
        for (double x : v) m += x;
        m /= double(v.size());
        for (double x : v) s2 += (x - m) * (x - m);
        return std::sqrt(s2 / double(v.size() - 1));
    };
    EXPECT_NEAR(a.J[1], 100 * sd(e) / sd(xn), 1e-9 * a.J[1]);
    EXPECT_NEAR(a.J[2], 100 * peakE / peakN, 1e-9 * a.J[2]);
    // A real plant lags: J1 a few ms, J2 and J3 of some per cent, well below 100.
    EXPECT_GT(a.J[0], 0.0);
    EXPECT_GT(a.J[1], 0.5);
    EXPECT_LT(a.J[1], 50.0);
    const auto& m = a.result.metrics.json();
    EXPECT_EQ(m["command"], "seismic");
    EXPECT_EQ(m["seismic"]["actuator"], "plant");
    EXPECT_EQ(m["controller"], "pi-lead");
    ASSERT_TRUE(m.contains("controller_uses_specimen"));  // as every table-controller run has it
    EXPECT_EQ(m["controller_uses_specimen"], false);
    // The chirp's frequency evaluation (over chirp.f0..f1) is no seismic criterion.
    for (const char* chirpOnly : {"FEI", "FEI_amplitude", "FEI_phase_deg", "FEI_delay_ms"})
        EXPECT_FALSE(m.contains(chirpOnly)) << chirpOnly;
    for (int j = 1; j <= 9; ++j)
        EXPECT_EQ(m["benchmark"]["J" + std::to_string(j)].get<double>(), a.J[size_t(j - 1)]) << j;
    std::printf("reference: J1 %.2f ms J2 %.3f %% J3 %.3f %%; simbody: J1 %.2f J2 %.3f J3 %.3f\n", a.J[0],
                a.J[1], a.J[2], b.J[0], b.J[1], b.J[2]);
}

TEST(SeismicRun, PiLeadSitsBetweenTheConvertersAsTheBenchmarksDiagramWiresThem) {
    // The diagram: the target through the A/D into the lead, the lead's
    // output through the D/A; the error (that - x_m, x_m unconverted)
    // through the A/D into the PI, its command through the D/A. Replayed
    // from the recorded target and reading with Tustin's maps written out
    // (docs/MODEL.md section 18), the command must be the recorded one.
    const SeismicLoopRun run = runSeismicLoop(seismicConfig("reference", {}), RunOutput{});
    ASSERT_EQ(run.result.status, RunStatus::Ok) << run.result.message;
    const TimeSeries& ts = run.result.series();
    const std::vector<double> xr = ts.get("x_ref"), xm = ts.get("x_table_meas"), u = ts.get("u_cmd"),
                              lead = ts.get("x_lead");
    const double Ts = 1.0 / 4096, q = 0x1p-18, kp = 2, ki = 95, b1 = 50.83163360273612,
                 b0 = 8570.397339444286, a0 = 8570.397339444286;
    const auto Q = [q](double v) { return std::clamp(std::round(v / q) * q, -3.8, 3.8); };
    double r1 = 0, w1 = 0, e1 = 0, u1 = 0, worstU = 0, worstLead = 0;
    for (size_t k = 0; k < xr.size(); ++k) {
        const double r = Q(xr[k]);
        const double w =
            ((2 * b1 / Ts + b0) * r + (b0 - 2 * b1 / Ts) * r1 - (a0 - 2 / Ts) * w1) / (2 / Ts + a0);
        const double target = Q(w), e = Q(target - xm[k]);
        const double uk = u1 + (kp + ki * Ts / 2) * e + (ki * Ts / 2 - kp) * e1;
        worstU = std::max(worstU, std::abs(Q(uk) - u[k]));
        worstLead = std::max(worstLead, std::abs(target - lead[k]));
        r1 = r, w1 = w, e1 = e, u1 = uk;
    }
    // The filters' own rounding (transposed direct form II there, the
    // difference equations here) is far below a quantizer step.
    EXPECT_LT(worstLead, 1e-3 * q);
    EXPECT_LT(worstU, 1e-3 * q);
}

TEST(SeismicRun, LoopRefusesASpecimenOtherThanTheSpring) {
    declareAllParameters();
    Config cfg = withSeismicDefaults(Config(), {});
    cfg.set("specimen", "quarter");
    try {
        runSeismicLoop(cfg, RunOutput{});
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("specimen"), std::string::npos) << e.what();
    }
}
