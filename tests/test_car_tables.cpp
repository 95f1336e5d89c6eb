// The car's tables as separate machines (docs/MODEL.md section 14): the
// robustness study draws each table's parameters on its own and both
// engines run each table on its own draw; a step on one table, the others
// holding, measures the coupling and ends where the statics of the
// statically determinate car put it.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Robustness.h"
#include "apps/runs/Run.h"
#include "models/Metrics.h"

using namespace vrths;
using namespace vrths::test;

namespace {

/// The car's drc chirp of `duration` s on four tables on `engine`, then the keys of `more` set.
Config carChirp(const std::string& engine, const std::string& duration,
                const std::vector<std::pair<std::string, std::string>>& more = {}) {
    declareAllParameters();
    Config cfg;
    cfg.set("specimen", "car");
    cfg.set("table.scale", "1");  // the numbers below are Tab. 2's table's
    cfg.set("tables", "4");
    cfg.set("controller", "drc");
    cfg.set("sensors.noise", "off");
    cfg.set("engine", engine);
    cfg.set("simbody.accuracy", "1e-7");
    cfg.set("chirp.duration", duration);
    for (const auto& [key, value] : more) cfg.set(key, value);
    return cfg;
}

std::string col(const char* quantity, int table) {
    return std::string(quantity) + "_" + std::to_string(table);
}

}  // namespace

// Draw 3 of seed 1 under the default spreads (bulk modulus 0.2, platen mass
// 0.1, leakage 0.5, valve gain 0.2; vehicle masses 0.1, stiffnesses 0.2,
// dampings 0): every table has its own values, each within its spread of
// the nominal one; the car's masses and stiffnesses are drawn, its dampers
// (spread 0) and geometry are not; the same seed and sample give the same
// plant, another seed another.
TEST(CarRobustness, EachTableDrawsItsOwnParametersReproducibly) {
    const Case c = Case::chirp(carChirp("reference", "1"));
    const PlantParams& nominal = c.plant();
    const SpreadParams spreads = SpreadParams::fromConfig(c.config());
    const PlantParams p = perturbedPlant(nominal, spreads, 1, 3);
    ASSERT_EQ(p.perTable.size(), 4u);
    const auto fields = {std::pair{&TableParams::bulkModulus, 0.2}, std::pair{&TableParams::platenMass, 0.1},
                         std::pair{&TableParams::leakage, 0.5}, std::pair{&TableParams::valveGain, 0.2}};
    for (const auto& [field, spread] : fields)
        for (int j = 0; j < 4; ++j) {
            const double v = p.tableParams(j).*field, v0 = nominal.table.*field;
            EXPECT_LE(std::abs(v / v0 - 1), spread + 1e-12) << j;
            EXPECT_NE(v, v0) << j;
            for (int k = 0; k < j; ++k) EXPECT_NE(v, p.tableParams(k).*field) << j << " " << k;
        }
    for (const auto& [v, v0, spread] : {std::tuple{p.car.bodyMass, nominal.car.bodyMass, 0.1},
                                        {p.car.bogiePitchInertia, nominal.car.bogiePitchInertia, 0.1},
                                        {p.car.wheelsetMass, nominal.car.wheelsetMass, 0.1},
                                        {p.car.primaryStiffness, nominal.car.primaryStiffness, 0.2},
                                        {p.car.secondaryStiffness, nominal.car.secondaryStiffness, 0.2}}) {
        EXPECT_NE(v, v0);
        EXPECT_LE(std::abs(v / v0 - 1), spread + 1e-12);
    }
    EXPECT_EQ(p.car.primaryDamping, nominal.car.primaryDamping);
    EXPECT_EQ(p.car.halfBogieSpacing, nominal.car.halfBogieSpacing);
    const PlantParams again = perturbedPlant(nominal, spreads, 1, 3),
                      other = perturbedPlant(nominal, spreads, 2, 3);
    for (int j = 0; j < 4; ++j) {
        EXPECT_EQ(again.tableParams(j).leakage, p.tableParams(j).leakage);
        EXPECT_NE(other.tableParams(j).leakage, p.tableParams(j).leakage);
    }
    EXPECT_EQ(again.car.bodyMass, p.car.bodyMass);
}

// The same chirp on every table: with identical tables the four respond
// identically (the car is symmetric and no difference of wheel-set motions
// drives it); each table on its own draw, they differ, and the Simbody plant
// and the Eigen reference model, each reading every table's own parameters,
// agree (as on the nominal drc run, tests/test_car_vbi.cpp).
TEST(CarRobustness, BothEnginesRunEachTableOnItsOwnParameters) {
    const Case ref = Case::chirp(carChirp("reference", "0.5"));
    const Case sb = Case::chirp(carChirp("simbody", "0.5"));
    const PlantParams p = perturbedPlant(ref.plant(), SpreadParams::fromConfig(ref.config()), 1, 3);
    const TimeSeries nominal = ref.runOn(ref.plant()).series();
    const TimeSeries a = ref.runOn(p).series(), b = sb.runOn(p).series();
    const double peak = peakOf(nominal.get("x_table_1"));
    EXPECT_LT(maxAbsDiff(nominal.get("x_table_1"), nominal.get("x_table_2")), 1e-9 * peak);
    EXPECT_GT(maxAbsDiff(a.get("x_table_1"), a.get("x_table_2")), 1e-3 * peak);
    for (int j = 1; j <= 4; ++j) {
        EXPECT_LT(maxAbsDiff(a.get(col("x_table", j)), b.get(col("x_table", j))),
                  3e-5 * peakOf(a.get(col("x_table", j))))
            << j;
        EXPECT_LT(maxAbsDiff(a.get(col("F_actuator", j)), b.get(col("F_actuator", j))),
                  3e-4 * peakOf(a.get(col("F_actuator", j))))
            << j;
    }
}

// The car on 2 tables on the benchmark's actuator: a draw gives each table
// its own beta1, beta2, a3 (Eq. 13's table is not drawn), both engines read
// each table's own, so the tables that moved alike on the nominal plant
// differ on the draw, and the Simbody plant and the Eigen reference agree.
TEST(CarRobustness, BenchmarkActuatorTablesRunOnTheirOwnDraws) {
    // The benchmark's actuator (sized for its 29 kg specimen) is no car's: the
    // interlocks off, the test compares the dynamics only.
    const std::vector<std::pair<std::string, std::string>> keys{
        {"tables", "2"},          {"actuator.model", "benchmark"},
        {"controller", "none"},   {"limits.force", "0"},
        {"limits.velocity", "0"}, {"limits.tracking_error", "0"},
        {"limits.stroke", "0"},   {"limits.specimen_acceleration", "0"}};
    Config rc = carChirp("reference", "0.5", keys), sc = carChirp("simbody", "0.5", keys);
    const Case ref = Case::chirp(rc), sb = Case::chirp(sc);
    const PlantParams p = perturbedPlant(ref.plant(), SpreadParams::fromConfig(ref.config()), 1, 3);
    ASSERT_EQ(p.perTableBenchmark.size(), 2u);
    EXPECT_TRUE(p.perTable.empty());
    for (double BenchmarkActuatorParams::*f :
         {&BenchmarkActuatorParams::beta1, &BenchmarkActuatorParams::beta2, &BenchmarkActuatorParams::a3}) {
        EXPECT_NE(p.benchmarkParams(0).*f, ref.plant().benchmark.*f);
        EXPECT_NE(p.benchmarkParams(0).*f, p.benchmarkParams(1).*f);
    }
    EXPECT_EQ(p.benchmarkParams(1).a1beta0, ref.plant().benchmark.a1beta0);
    const TimeSeries nominal = ref.runOn(ref.plant()).series();
    const RunResult ra = ref.runOn(p), rb = sb.runOn(p);
    ASSERT_EQ(ra.run.stats.status, RunStatus::Ok);
    ASSERT_EQ(rb.run.stats.status, RunStatus::Ok);
    const TimeSeries &a = ra.series(), &b = rb.series();
    const double peak = peakOf(nominal.get("x_table_1"));
    EXPECT_LT(maxAbsDiff(nominal.get("x_table_1"), nominal.get("x_table_2")), 1e-9 * peak);
    EXPECT_GT(maxAbsDiff(a.get("x_table_1"), a.get("x_table_2")), 1e-4 * peak);
    for (int j = 1; j <= 2; ++j)
        EXPECT_LT(maxAbsDiff(a.get(col("x_table", j)), b.get(col("x_table", j))),
                  3e-5 * peakOf(a.get(col("x_table", j))))
            << j;
}

// A 1 mm step on table 1 of 4 (drc, the others holding 0; 5 mm would trip
// limits.force at once). The car is statically determinate on its four
// wheel sets, so once the transient has died out no spring is loaded: the
// holding tables are back at 0, table 1 at the step A, and the car sits on
// them rigidly: bogie 1 (its axles at +-l_t, the front one on table 1) at
// A/2 pitched A/(2 l_t) nose up, bogie 2 at 0, and the car body on the bogie
// centres (+-l_c) at A/4 pitched A/(4 l_c) (measured within 7e-5 A after
// 6 s, the body bounce's decay). On the way the same bogie's other table
// (2) moves 4.9 % of the step, the other bogie's (3, 4: reached only
// through the car body) 0.045 %; metrics.json's coupling reports each
// table's peak against the step, and the Simbody plant gives the same peaks.
TEST(CarCoupling, AStepOnOneTableEndsAtTheStaticsOfTheDeterminateCar) {
    Config cfg = carChirp("reference", "6",
                          {{"chirp.signal", "step"}, {"chirp.table", "1"}, {"chirp.amplitude", "0.001"}});
    const Case c = Case::chirp(cfg);
    const RunResult r = c.runOn(c.plant());
    const TimeSeries& ts = r.series();
    const double A = 0.001, lc = c.plant().car.halfBogieSpacing, lt = c.plant().car.halfWheelbase;
    const auto last = [&ts](const std::string& name) { return ts.get(name).back(); };
    EXPECT_NEAR(last("x_table_1"), A, 1e-3 * A);
    for (int j = 2; j <= 4; ++j) EXPECT_NEAR(last(col("x_table", j)), 0.0, 1e-3 * A) << j;
    EXPECT_NEAR(last("x_bogie_1"), A / 2, 1e-3 * A);
    EXPECT_NEAR(last("theta_bogie_1"), A / (2 * lt), 1e-3 * A / lt);
    EXPECT_NEAR(last("x_bogie_2"), 0.0, 1e-3 * A);
    EXPECT_NEAR(last("x_carbody"), A / 4, 1e-3 * A);
    EXPECT_NEAR(last("theta_carbody"), A / (4 * lc), 1e-3 * A / lc);
    const auto& coupling = r.metrics.json().at("coupling");
    EXPECT_EQ(coupling.at("signal"), "step");
    std::vector<double> ratio;
    for (const auto& o : coupling.at("tables")) {
        const int j = o.at("table").get<int>();
        EXPECT_NEAR(o.at("peak_ratio").get<double>(), peakOf(ts.get(col("x_table", j))) / A, 1e-12) << j;
        ratio.push_back(o.at("peak_ratio").get<double>());
    }
    ASSERT_EQ(ratio.size(), 3u);
    EXPECT_GT(ratio[0], 1e-2);
    EXPECT_GT(ratio[0], 30 * std::max(ratio[1], ratio[2]));
    // The step's first second (the peaks at 61 ms and 0.74 s) on both engines.
    cfg.set("chirp.duration", "1");
    const RunResult e = Case::chirp(cfg).runOn(c.plant());
    cfg.set("engine", "simbody");
    const RunResult s = Case::chirp(cfg).runOn(c.plant());
    const auto& ec = e.metrics.json().at("coupling").at("tables");
    const auto& sc = s.metrics.json().at("coupling").at("tables");
    for (size_t j = 0; j < 3; ++j) {
        const double expected = ec[j].at("peak_ratio").get<double>();
        EXPECT_NEAR(sc[j].at("peak_ratio").get<double>(), expected, 2e-5 * expected) << j + 2;
    }
}

namespace {

/// x[first, first + count) of a column.
std::vector<double> rowsOf(const TimeSeries& ts, const std::string& name, size_t first, size_t count) {
    const std::vector<double> x = ts.get(name);
    return std::vector<double>(x.begin() + long(first), x.begin() + long(first + count));
}

}  // namespace

// metrics.window with the car: each window gives each table's J1-J3 over
// its rows (computed here again from the series) and the worst of them;
// with metrics.keep_series = off as well, the whole run's per-table J2 and
// J3 merged from the windows are the whole series' (the run with the
// series), and so are the peaks.
TEST(CarWindows, EachTablesWindowIsItsRowsAndTheMergedWholeRunIsTheSeries) {
    Config cfg =
        carChirp("reference", "4", {{"tables", "2"}, {"sensors.noise", "on"}, {"metrics.window", "2"}});
    const Case c = Case::chirp(cfg);
    const RunResult r = c.run();
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const TimeSeries& ts = r.series();
    const auto& windows = r.metrics.json().at("windows");
    ASSERT_EQ(windows.size(), 2u);
    size_t first = 0;
    for (const auto& w : windows) {
        const size_t n = w.at("samples").get<size_t>();
        ASSERT_EQ(w.at("tables").size(), 2u);
        double worst = 0;
        for (const auto& o : w.at("tables")) {
            const int j = o.at("table").get<int>();
            const auto xm = rowsOf(ts, col("x_table", j), first, n),
                       xd = rowsOf(ts, col("x_ref", j), first, n);
            EXPECT_DOUBLE_EQ(o.at("J2_nrms_percent").get<double>(), nrmsJ2(xm, xd)) << j;
            EXPECT_DOUBLE_EQ(o.at("J3_peak_percent").get<double>(), peakJ3(xm, xd)) << j;
            worst = std::max(worst, nrmsJ2(xm, xd));
        }
        EXPECT_DOUBLE_EQ(w.at("J2_nrms_percent").get<double>(), worst);
        first += n;
    }
    cfg.set("metrics.keep_series", "off");
    const RunResult off = Case::chirp(cfg).run();
    ASSERT_EQ(off.status, RunStatus::Ok) << off.message;
    const auto& m = off.metrics.json();
    ASSERT_EQ(m.at("tables_tracking").size(), 2u);
    for (const auto& o : m.at("tables_tracking")) {
        const int j = o.at("table").get<int>();
        const auto xm = ts.get(col("x_table", j)), xd = ts.get(col("x_ref", j));
        EXPECT_NEAR(o.at("J2_nrms_percent").get<double>(), nrmsJ2(xm, xd), 1e-9 * nrmsJ2(xm, xd)) << j;
        EXPECT_NEAR(o.at("J3_peak_percent").get<double>(), peakJ3(xm, xd), 1e-9 * peakJ3(xm, xd)) << j;
    }
    const auto& whole = r.metrics.json();
    EXPECT_NEAR(m.at("J2_nrms_percent").get<double>(), whole.at("J2_nrms_percent").get<double>(),
                1e-9 * whole.at("J2_nrms_percent").get<double>());
    EXPECT_EQ(m.at("worst_table"), whole.at("worst_table"));
    EXPECT_EQ(m.at("max_abs_x_table_per_table"), whole.at("max_abs_x_table_per_table"));
    EXPECT_EQ(m.at("max_carbody_acceleration_m_s2"), whole.at("max_carbody_acceleration_m_s2"));
    EXPECT_EQ(off.series().rows(), 0u);  // the rows are gone, evaluated window by window
}

// faults.overrun_probability on several tables: one controller runs every
// table's law, so an overrun holds every table's command alike: the tables'
// overrun columns are equal, the count is the overrun updates', and every
// table's command over an overrun and the samples the busy controller
// misses is the one before it.
TEST(CarFaults, AnOverrunHoldsEveryTablesCommandAlike) {
    Config cfg = carChirp("reference", "2");
    cfg.set("tables", "4");
    cfg.set("faults.overrun_probability", "0.05");
    cfg.set("faults.overrun_samples", "2");
    const RunResult r = Case::chirp(cfg).run();
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const TimeSeries& ts = r.series();
    const auto o1 = ts.get("overrun_1");
    long overruns = 0;
    for (double v : o1) overruns += v > 0.5 ? 1 : 0;
    EXPECT_GT(overruns, 20);
    EXPECT_EQ(r.metrics.json().at("controller_overruns").get<long>(), overruns);
    for (int j = 2; j <= 4; ++j) EXPECT_EQ(ts.get(col("overrun", j)), o1) << j;
    for (int j = 1; j <= 4; ++j) {
        const auto u = ts.get(col("u_cmd", j));
        for (size_t k = 1; k + 1 < u.size(); ++k)
            if (o1[k] > 0.5) {  // held over [t_k, t_k+2): the busy controller misses k + 1
                EXPECT_EQ(u[k], u[k - 1]) << j << " " << k;
                EXPECT_EQ(u[k + 1], u[k - 1]) << j << " " << k;
            }
    }
}

namespace {

Config carVbi(const std::string& load) {
    return configOf({{"specimen", "car"},
                     {"tables", "4"},
                     {"controller", "none"},
                     {"sensors.noise", "off"},
                     {"engine", "reference"},
                     {"bridge.spans", "32,32"},
                     {"load", load}});
}

}  // namespace

// load = moving-force with the car: every axle carries load.force (F_I_i =
// F at every sample), and on the linear bridge twice the force deflects it
// twice as much. Needs i33-sub's substructure (the car's axles carrying
// load.force).
TEST(CarMovingForce, EveryAxleCarriesLoadForceAndTheBridgeIsLinearInIt) {
    Config cfg = carVbi("moving-force");
    cfg.set("load.force", "30000");
    const RunResult one = Case::vbi(cfg).run();
    ASSERT_EQ(one.status, RunStatus::Ok) << one.message;
    for (int i = 1; i <= 4; ++i)
        for (double F : one.series().get(col("F_I", i))) ASSERT_NEAR(F, 30000.0, 1e-9 * 30000.0) << i;
    cfg.set("load.force", "60000");
    const RunResult two = Case::vbi(cfg).run();
    ASSERT_EQ(two.status, RunStatus::Ok) << two.message;
    const auto w1 = one.series().get("midspan_1"), w2 = two.series().get("midspan_1");
    ASSERT_EQ(w1.size(), w2.size());
    double worst = 0;
    for (size_t k = 0; k < w1.size(); ++k) worst = std::max(worst, std::abs(w2[k] - 2 * w1[k]));
    EXPECT_GT(peakOf(w1), 0.0);
    EXPECT_LT(worst, 1e-9 * peakOf(w2));
}

// train behind the car: its loads add to the car's on the linear bridge.
// With every load a constant force (load = moving-force, train = constant)
// the midspan deflection of car and train is the car's alone plus the
// train's alone (the car's force 0) over the car's run. Needs the branches
// that make the substructure carry the train's axles with the car (i33-sub)
// and load.force per axle.
TEST(CarTrain, TheTrainsLoadsAddToTheCarsOnTheLinearBridge) {
    Config cfg = carVbi("moving-force");
    cfg.set("load.force", "40000");
    const RunResult car = Case::vbi(cfg).run();
    cfg.set("train", "constant");
    cfg.set("train.cars", "2");
    const RunResult both = Case::vbi(cfg).run();
    cfg.set("load.force", "0");
    const RunResult train = Case::vbi(cfg).run();
    for (const RunResult* r : {&car, &both, &train}) ASSERT_EQ(r->status, RunStatus::Ok) << r->message;
    const auto a = car.series().get("midspan_1"), b = both.series().get("midspan_1"),
               t = train.series().get("midspan_1");
    ASSERT_GT(b.size(), a.size());  // the consist is longer than the car
    ASSERT_EQ(b.size(), t.size());
    double worst = 0;
    for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(b[k] - a[k] - t[k]));
    EXPECT_GT(peakOf(t), 0.5 * peakOf(a));  // the train loads the bridge
    EXPECT_LT(worst, 1e-9 * peakOf(b));
}
