// Limit detectors and interlocks: each limit, made to be exceeded,
// trips at the first sample beyond it, ends the run with status 3 and
// "status": "interlock", keeps every sample up to and including the trip
// sample and holds the command; numerical failure takes the same path; the
// defaults never trip a normal run of any built-in controller.
#include <gtest/gtest.h>

#include <csignal>
#include <functional>
#include <limits>
#include <memory>
#include <regex>

#include "SafetySupport.h"
#include "apps/engines/FixedStepLoop.h"
#include "apps/runs/ExitStatus.h"
#include "apps/runs/Run.h"
#include "controllers/loop/Interrupt.h"
#include "models/Specimen.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

struct LimitCase {
    std::string limit;                                          // the reason expected in metrics.json
    std::string args;                                           // what makes the run exceed it
    double threshold;                                           // the limit set in args
    std::function<double(const TimeSeries&, size_t)> quantity;  // |checked quantity| at a row
};

double column(const TimeSeries& ts, size_t row, const char* name) { return ts.at(row, ts.column(name)); }

std::vector<LimitCase> limitCases() {
    const auto abs = [](const char* name) {
        return [name](const TimeSeries& ts, size_t r) { return std::abs(column(ts, r, name)); };
    };
    const auto chirp = [](const std::string& key) {
        return "chirp --engine reference --sensors.noise off" + limitsOffExcept(key);
    };
    return {
        // 0.2 m chirp: the platen passes 0.1 m.
        {"limits.stroke", chirp("limits.stroke") + " --chirp.amplitude 0.2 --limits.stroke 0.1", 0.1,
         abs("x_table")},
        // The default chirp peaks at 0.133 m/s on the bare proportional loop.
        {"limits.velocity", chirp("limits.velocity") + " --limits.velocity 0.1", 0.1, abs("v_table")},
        {"limits.force", chirp("limits.force") + " --limits.force 3000", 3000, abs("F_actuator")},
        {"limits.pressure", chirp("limits.pressure") + " --limits.pressure 1e6", 1e6, abs("p_load")},
        // none lags by ~52 ms: its error reaches 7.2 mm.
        {"limits.tracking_error", chirp("limits.tracking_error") + " --limits.tracking_error 0.005", 0.005,
         [](const TimeSeries& ts, size_t r) {
             return std::abs(column(ts, r, "x_table") - column(ts, r, "x_ref"));
         }},
        // The bogie reaches ~5 m/s^2 at the end of the chirp.
        {"limits.specimen_acceleration",
         chirp("limits.specimen_acceleration") + " --limits.specimen_acceleration 2", 2,
         [](const TimeSeries& ts, size_t r) {
             return std::max(std::abs(column(ts, r, "a_bogie")), std::abs(column(ts, r, "a_carbody")));
         }},
        // A 0.5 m chirp asks for more flow than the valve gives: |p_L| reaches p_s.
        {"limits.valve_saturation_samples",
         chirp("limits.valve_saturation_samples") +
             " --chirp.amplitude 0.5 --limits.valve_saturation_samples 20",
         20,
         [](const TimeSeries& ts, size_t r) {
             double run = 0;  // consecutive clamped samples up to row r
             for (size_t i = r + 1; i-- > 0 && column(ts, i, "valve_saturated") == 1.0;) ++run;
             return run;
         }},
    };
}

struct Tripped {
    int status;
    std::string json;
    TimeSeries ts;
};

Tripped runTripped(const std::string& args, const std::string& name) {
    const std::string dir = tempPath(name);
    Tripped t;
    std::string err;
    t.status = runVrths(args + " --out " + dir, &err);
    t.json = slurp(dir + "/metrics.json");
    EXPECT_TRUE(fs::exists(dir + "/timeseries.csv")) << args;
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv.part")) << args;
    EXPECT_TRUE(fs::exists(dir + "/config.ini")) << args;
    t.ts = TimeSeries::readCsv(dir + "/timeseries.csv");
    EXPECT_NE(err.find("stopped at"), std::string::npos) << err;
    fs::remove_all(dir);
    return t;
}

/// The common contract of a tripped run.
void expectKeptUpToTheTrip(const Tripped& t, const std::string& limit) {
    EXPECT_EQ(t.status, 3) << limit;
    EXPECT_EQ(jsonRaw(t.json, "status"), "interlock") << limit;
    EXPECT_EQ(jsonRaw(t.json, "limit"), limit);
    const long sample = long(jsonNumber(t.json, "sample"));
    ASSERT_GE(sample, 1) << limit;
    // Every sample up to and including the trip sample, none after.
    ASSERT_EQ(long(t.ts.rows()), sample + 1) << limit;
    EXPECT_EQ(long(jsonNumber(t.json, "samples")), sample + 1);
    const size_t last = t.ts.rows() - 1;
    EXPECT_NEAR(column(t.ts, last, "t"), jsonNumber(t.json, "time_s"), 1e-9) << limit;
    EXPECT_NEAR(column(t.ts, last, "t"), 1e-3 * double(sample), 1e-9) << limit;
    // The interlock held the command: the trip sample's u_cmd is the previous one.
    EXPECT_EQ(column(t.ts, last, "u_cmd"), column(t.ts, last - 1, "u_cmd")) << limit;
}

}  // namespace

TEST(Interlock, EachLimitTripsAtTheFirstSampleBeyondItAndKeepsEverySample) {
    for (const LimitCase& c : limitCases()) {
        SCOPED_TRACE(c.limit);
        const Tripped t = runTripped(c.args, "limit");
        expectKeptUpToTheTrip(t, c.limit);
        ASSERT_GE(t.ts.rows(), 2u);
        const size_t last = t.ts.rows() - 1;
        // The trip sample exceeds the threshold; no sample before it did.
        EXPECT_GT(c.quantity(t.ts, last), c.threshold);
        for (size_t r = 0; r < last; ++r) ASSERT_LE(c.quantity(t.ts, r), c.threshold) << "row " << r;
        EXPECT_DOUBLE_EQ(jsonNumber(t.json, "threshold"), c.threshold);
        EXPECT_GT(std::abs(jsonNumber(t.json, "value")), c.threshold);
    }
}

TEST(Interlock, SimbodyTripsAtTheSameSampleAsTheReference) {
    const std::string args = "chirp --sensors.noise off" + limitsOffExcept("limits.stroke") +
                             " --chirp.amplitude 0.2 --limits.stroke 0.1 --chirp.duration 2";
    const Tripped s = runTripped(args + " --engine simbody", "stroke_simbody");
    const Tripped r = runTripped(args + " --engine reference", "stroke_reference");
    expectKeptUpToTheTrip(s, "limits.stroke");
    EXPECT_EQ(s.ts.rows(), r.ts.rows());
    EXPECT_EQ(jsonRaw(s.json, "engine"), "simbody");
    EXPECT_GT(std::abs(column(s.ts, s.ts.rows() - 1, "x_table")), 0.1);
}

TEST(Interlock, NonFiniteStateStopsTheRunWithItsOwnReason) {
    // k_p = 1000 makes RK4 at 0.1 ms unstable: the state overflows to Inf/NaN.
    const Tripped t = runTripped(
        "chirp --engine reference --sensors.noise off --table.kp 1000" + limitsOffExcept(), "nonfinite");
    expectKeptUpToTheTrip(t, "numerical.non_finite");
    const size_t last = t.ts.rows() - 1;
    bool anyNonFinite = false;
    for (const char* c : {"x_table", "v_table", "a_table", "p_load", "F_actuator"})
        anyNonFinite = anyNonFinite || !std::isfinite(column(t.ts, last, c));
    EXPECT_TRUE(anyNonFinite);
    for (size_t r = 0; r < last; ++r)
        for (const char* c : {"x_table", "v_table", "a_table", "p_load"})
            ASSERT_TRUE(std::isfinite(column(t.ts, r, c))) << r << " " << c;
    EXPECT_FALSE(jsonRaw(t.json, "quantity").empty());
}

namespace {

/// u = x_r, except at sample `bad` where it returns `value` (a broken law).
class BrokenController : public Controller {
public:
    BrokenController(long bad, double value) : m_bad(bad), m_value(value) {}
    double update(double x_ref, const Measurement&) override { return m_k++ == m_bad ? m_value : x_ref; }

private:
    long m_bad, m_k = 0;
    double m_value;
};

EngineRun runBroken(const std::string& engine, long bad, double value, long lastSample) {
    PlantParams plant;
    BrokenController c(bad, value);
    const ChirpParams chirp;
    TimeFunctionReference ref([&chirp](double t) { return chirp.at(t); });
    SensorParams quiet;
    quiet.noise = false;
    SampledLoop loop(c, ref, quiet, 1, plant.vehicle.massNames());
    loop.setLimits(LimitParams::disabled());
    EngineRun r;
    r.stats = runEngine(engineNamed(engine), plant, loop, lastSample);
    r.series = loop.series();
    return r;
}

}  // namespace

TEST(Interlock, NonFiniteCommandIsHeldAndStopsBothEngines) {
    for (const char* engine : {"reference", "simbody"}) {
        const EngineRun r = runBroken(engine, 100, std::numeric_limits<double>::quiet_NaN(), 1000);
        EXPECT_EQ(r.stats.status, RunStatus::Interlock) << engine;
        EXPECT_NE(r.stats.message.find("numerical.non_finite"), std::string::npos) << r.stats.message;
        ASSERT_EQ(r.series.rows(), 101u) << engine;
        const auto u = r.series.get("u_cmd");
        EXPECT_EQ(u[100], u[99]) << engine;  // the previous command stays held
        EXPECT_TRUE(std::isfinite(u[100]));
    }
}

TEST(Interlock, AnIntegratorThatCannotProceedStopsTheRunWithItsOwnReason) {
    // 1e250 m is finite, so the loop applies it; the plant's derivatives then
    // overflow. RK4 carries the overflow into the state, which the next
    // sample shows (numerical.non_finite); Simbody's error-controlled
    // integrator cannot advance past t = 0.05 s (numerical.integrator). Both
    // keep the samples before.
    const std::pair<const char*, const char*> cases[] = {{"reference", "numerical.non_finite"},
                                                         {"simbody", "numerical.integrator"}};
    for (const auto& c : cases) {
        const EngineRun r = runBroken(c.first, 50, 1e250, 500);
        EXPECT_EQ(r.stats.status, RunStatus::Interlock) << c.first;
        EXPECT_EQ(r.stats.message.rfind(c.second, 0), 0u) << c.first << ": " << r.stats.message;
        EXPECT_EQ(std::count(r.stats.message.begin(), r.stats.message.end(), '\n'), 0);
        EXPECT_GE(r.series.rows(), 51u) << c.first;
        EXPECT_LE(r.series.rows(), 52u) << c.first;
    }
}

namespace {

/// The chirp on every one of `tables` tables.
class ChirpOnTables : public ReferenceSource {
public:
    explicit ChirpOnTables(size_t tables) : m_tables(tables) {}
    double reference(long, double t, const Measurement&) override { return m_chirp.at(t); }
    size_t channels() const override { return m_tables; }
    void references(long, double t, const Measurement*, double* xr) override {
        for (size_t j = 0; j < m_tables; ++j) xr[j] = m_chirp.at(t);
    }

private:
    size_t m_tables;
    ChirpParams m_chirp;
};

/// runBroken for the car on 2 tables, every table's law broken at `bad`.
EngineRun runBrokenCar(const std::string& engine, long bad, double value, long lastSample) {
    PlantParams plant;
    plant.specimen = SpecimenKind::Car;
    plant.tables = 2;
    std::vector<std::unique_ptr<Controller>> laws;
    for (int j = 0; j < plant.tables; ++j) laws.push_back(std::make_unique<BrokenController>(bad, value));
    DecentralizedController law(std::move(laws));
    ChirpOnTables ref(size_t(plant.tables));
    SensorParams quiet;
    quiet.noise = false;
    SampledLoop loop(law, ref, quiet, 1, specimenColumns(describeSpecimen(plant)));
    loop.setLimits(LimitParams::disabled());
    EngineRun r;
    r.stats = runEngine(engineNamed(engine), plant, loop, lastSample);
    r.series = loop.series();
    return r;
}

/// The one shape of a numerical failure's message on every engine.
bool numericalFailureShape(const std::string& message) {
    static const std::regex shape(R"(numerical\.(non_finite|integrator): [^\n]+ at t = [0-9]+\.[0-9]{4} s)");
    return std::regex_match(message, shape);
}

}  // namespace

TEST(Interlock, NumericalFailureReadsTheSameOnEveryEngine) {
    // A command of 1e250 m at sample 50 (as above) on the quarter vehicle's
    // and the car's plants, both engines: status interlock (exit 3), one
    // message "numerical.<reason>: <what> at t = <t> s", the samples before
    // kept. Simbody's integrator failure once read without its time.
    struct Case {
        const char* name;
        EngineRun run;
    };
    const Case cases[] = {{"quarter reference", runBroken("reference", 50, 1e250, 500)},
                          {"quarter simbody", runBroken("simbody", 50, 1e250, 500)},
                          {"car reference", runBrokenCar("reference", 50, 1e250, 500)},
                          {"car simbody", runBrokenCar("simbody", 50, 1e250, 500)}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        EXPECT_EQ(c.run.stats.status, RunStatus::Interlock);
        EXPECT_EQ(exitStatusFor(c.run.stats.status), kExitStopped);
        EXPECT_TRUE(numericalFailureShape(c.run.stats.message)) << c.run.stats.message;
        EXPECT_GE(c.run.series.rows(), 51u);
        EXPECT_LE(c.run.series.rows(), 52u);
    }
}

TEST(Interlock, NumericalFailureOfEveryStandardModelExitsThreeAsAnyEngine) {
    // A primary suspension of 1e15 N/m makes RK4 at 4 substeps per 1 ms
    // unstable: the state overflows within ~0.1 s. The standard models and
    // standard-sampled (the quarter vehicle's and the car's) stop as the
    // reference engine does; standard-sampled once ended "failed" with exit 1.
    // Each specimen's own key: the other's would be refused as unread.
    const std::string quarter = " --vehicle.stiffnesses 1e15,112500", car = " --car.primary_stiffness 1e15";
    for (const std::string args :
         {"--controller standard-sampled" + quarter, "--controller standard" + quarter,
          "--specimen car --tables 2 --controller standard-sampled" + car,
          "--specimen car --tables 2 --controller standard" + car}) {
        SCOPED_TRACE(args);
        const Tripped t = runTripped("vbi --engine reference " + args, "standard_nonfinite");
        expectKeptUpToTheTrip(t, "numerical.non_finite");
        EXPECT_TRUE(numericalFailureShape(jsonRaw(t.json, "message"))) << jsonRaw(t.json, "message");
    }
}

namespace {

/// A plant at rest whose advance from sample `failAt` throws or leaves a
/// state variable that no sampled quantity shows not finite.
class FailingPlant : public FixedStepPlant {
public:
    FailingPlant(long failAt, bool throws) : m_failAt(failAt), m_throws(throws) {}
    void sample(long, double t, const std::vector<double>&, PlantSample& s) override { s.t = t; }
    long advance(double t, double h, long, const std::vector<double>&) override {
        if (std::lround(t / h) == m_failAt) {
            if (m_throws) throw std::runtime_error("step failed");
            m_finite = false;
        }
        return 0;
    }
    bool finite() const override { return m_finite; }

private:
    long m_failAt;
    bool m_throws;
    bool m_finite = true;
};

}  // namespace

TEST(Interlock, NumericalFailureOfTheFixedStepLoopStopsAtItsSample) {
    NoneController none;
    TimeFunctionReference ref([](double) { return 0.0; });
    SensorParams quiet;
    quiet.noise = false;
    for (const bool throws : {false, true}) {
        SCOPED_TRACE(throws ? "throws" : "non-finite state");
        SampledLoop loop(none, ref, quiet, 1, {});
        FailingPlant plant(10, throws);
        const EngineStats stats =
            runFixedStepLoop(plant, "reference", 1e-3, 4, loop, 100, EngineClock::now());
        // A throw at the advance from sample 10 stops there; a state gone
        // non-finite then is seen at sample 11, after its row.
        const long last = throws ? 10 : 11;
        EXPECT_EQ(stats.status, RunStatus::Interlock);
        EXPECT_EQ(exitStatusFor(stats.status), kExitStopped);
        EXPECT_EQ(stats.message, throws ? "numerical.integrator: step failed at t = 0.0100 s"
                                        : "numerical.non_finite: state not finite at t = 0.0110 s");
        ASSERT_TRUE(loop.stop());
        EXPECT_EQ(loop.stop()->sample, last);
        EXPECT_EQ(long(loop.series().rows()), last + 1);
        EXPECT_EQ(stats.steps, 4 * (throws ? 10 : 11));
    }
}

TEST(Interlock, DefaultLimitsNeverTripANormalRunOfAnyBuiltInController) {
    for (const char* c : {"none", "outer", "dob", "drc"}) {
        for (const char* command : {"chirp", "vbi"}) {
            const std::string dir = tempPath("defaults");
            std::string err;
            EXPECT_EQ(
                runVrths(std::string(command) + " --engine reference --controller " + c + " --out " + dir,
                         &err),
                0)
                << command << " " << c << ": " << err;
            EXPECT_EQ(jsonRaw(slurp(dir + "/metrics.json"), "status"), "ok") << command << " " << c;
            fs::remove_all(dir);
        }
    }
}

TEST(Interlock, LimitsAreCheckedOnTheTruePlantNotTheFeedbackSensors) {
    // A stuck LVDT reads 0 from t = 0 on; the stroke detector still sees the
    // platen pass 0.1 m.
    const Tripped t =
        runTripped("chirp --engine reference --sensors.noise off" + limitsOffExcept("limits.stroke") +
                       " --chirp.amplitude 0.2 --limits.stroke 0.1 --faults.stuck_sensor displacement",
                   "true_plant");
    expectKeptUpToTheTrip(t, "limits.stroke");
    EXPECT_EQ(maxAbsColumn(t.ts, "x_table_meas"), 0.0);
}

TEST(Interlock, SampledLoopStopsOnEngineFailureAndIgnoresLaterSamples) {
    NoneController none;
    TimeFunctionReference ref([](double) { return 0.0; });
    SensorParams quiet;
    quiet.noise = false;
    SampledLoop loop(none, ref, quiet, 1, {});
    PlantSample s;
    EXPECT_EQ(loop.onSample(0, s), 0.0);
    loop.engineFailure(0.0005, "numerical.integrator", "step size too small");
    ASSERT_TRUE(loop.stopRequested());
    EXPECT_EQ(loop.stop()->reason, "numerical.integrator");
    EXPECT_EQ(loop.stop()->status, RunStatus::Interlock);
    s.t = 0.001;
    loop.onSample(1, s);  // after a stop: nothing recorded
    EXPECT_EQ(loop.samples(), 1);
}
