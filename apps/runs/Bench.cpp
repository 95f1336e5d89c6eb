#include "Bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "apps/engines/SimbodyBuild.h"
#include "bridge/ModalBridge.h"
#include "controllers/Controller.h"
#include "models/TimeSeries.h"

namespace fs = std::filesystem;

namespace vrths {

namespace {

using Clock = std::chrono::steady_clock;

/// A number of a JSON object (metrics.json); NaN when absent (or null).
double jsonNumber(const nlohmann::ordered_json& metrics, const std::string& key) {
    return metrics.is_object() && metrics.contains(key) && metrics.at(key).is_number()
               ? metrics.at(key).get<double>()
               : NAN;
}

/// An empty path of this process's own in the temporary directory.
std::string scratchPath(const std::string& name) {
    const std::string path = (fs::temp_directory_path() / (name + std::to_string(getpid()))).string();
    fs::remove_all(path);
    return path;
}

/// Runs `vrths ARGS [--engine ENGINE] --out DIR` once; its measurements.
BenchMeasurement measureRun(const RunBinary& runBinary, const std::string& name, const std::string& engine,
                            const std::vector<std::string>& args) {
    BenchMeasurement r;
    r.name = name;
    r.engine = engine;
    const std::string dir = scratchPath("vrths_bench_");
    std::vector<std::string> argv = args;
    if (!engine.empty()) argv.insert(argv.end(), {"--engine", engine});
    argv.insert(argv.end(), {"--out", dir});
    const ProcessMeasurement child = runBinary(argv);
    r.processWall = child.wallSeconds;
    r.peakMB = child.peakMB;
    r.status = child.exitCode == 0 ? RunStatus::Ok : RunStatus::Failed;
    nlohmann::ordered_json m;
    try {
        m = readJsonFile(dir + "/metrics.json");
    } catch (const std::exception&) {  // no metrics: the numbers are NaN
    }
    r.simulated = jsonNumber(m, "simulated_time_s");
    r.engineWall = jsonNumber(m, "wall_time_s");
    r.steps = long(jsonNumber(m, "integrator_steps"));
    r.realizations = long(jsonNumber(m, "realizations"));
    fs::remove_all(dir);
    return r;
}

/// measureRun `repeats` times, sorted by `wall`, the fastest first.
std::vector<BenchMeasurement> measureRuns(const RunBinary& runBinary, const std::string& name,
                                          const std::string& engine, const std::vector<std::string>& args,
                                          int repeats, double BenchMeasurement::*wall) {
    std::vector<BenchMeasurement> runs;
    for (int i = 0; i < repeats; ++i) runs.push_back(measureRun(runBinary, name, engine, args));
    std::stable_sort(runs.begin(), runs.end(),
                     [wall](const auto& a, const auto& b) { return a.*wall < b.*wall; });
    return runs;
}

/// The fastest run by engine wall time, with the median and slowest engine
/// wall times and the largest peak memory; failed if any run failed.
BenchMeasurement measureRepeated(const RunBinary& runBinary, const std::string& name,
                                 const std::string& engine, const std::vector<std::string>& args,
                                 int repeats) {
    const auto runs = measureRuns(runBinary, name, engine, args, repeats, &BenchMeasurement::engineWall);
    BenchMeasurement best = runs.front();
    best.repeats = repeats;
    best.engineWallMedian = runs[runs.size() / 2].engineWall;
    best.engineWallMax = runs.back().engineWall;
    for (const auto& r : runs) {
        best.peakMB = std::max(best.peakMB, r.peakMB);
        if (r.status != RunStatus::Ok) best.status = r.status;
    }
    return best;
}

CommandTiming timeCommand(const RunBinary& runBinary, const std::string& name,
                          const std::vector<std::string>& args, int repeats) {
    const auto runs = measureRuns(runBinary, name, "", args, repeats, &BenchMeasurement::processWall);
    CommandTiming t{runs.front().processWall, runs[runs.size() / 2].processWall, runs.back().processWall};
    for (const auto& r : runs)
        if (r.status != RunStatus::Ok) t.status = r.status;
    return t;
}

/// studies/scaling_200.ini, written where the child can read it from any directory.
std::string writeScalingStudy() {
    const std::string path = scratchPath("vrths_bench_study_") + ".ini";
    std::ofstream(path)
        << "[base]\nengine = reference\ncontroller = drc\nchirp.duration = 2\nsweep.save = metrics\n"
           "[axes]\nrun.seed = 1:200\n[sweep]\nmode = grid\ncommand = chirp\n";
    return path;
}

/// A result the compiler cannot prove unused, so the timed work is done.
volatile double g_sink = 0;

/// Times `samples` calls of call(k) (each returning a result to keep), after
/// 1000 untimed warm-up calls; prepare(k) sets up each call outside the timing.
template <class Prepare, class Call>
SampleCost timeCalls(const std::string& piece, long samples, Prepare prepare, Call call) {
    std::vector<double> us;
    us.reserve(size_t(samples));
    double sink = 0;
    for (long k = 0; k < samples + 1000; ++k) {
        prepare(k);
        const auto t0 = Clock::now();
        sink += call(k);
        const auto t1 = Clock::now();
        if (k >= 1000) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    g_sink = sink;
    std::sort(us.begin(), us.end());
    SampleCost s;
    s.piece = piece;
    s.median = us[us.size() / 2];
    s.p99 = us[size_t(0.99 * double(us.size() - 1))];
    s.max = us.back();
    return s;
}

/// A table's measurements at t of a 5 mm, 1 Hz sine shifted by `phase` [rad].
void sineMeasurement(Measurement& y, double t, double phase) {
    y.t = t;
    y.x_table = 0.005 * std::sin(2 * M_PI * t + phase);
    y.a_table = -0.005 * 4 * M_PI * M_PI * std::sin(2 * M_PI * t + phase);
    y.F_actuator = 1e3 * std::sin(2 * M_PI * t + 0.3 + phase);
}

SampleCost timeControllerUpdate(const std::string& name, long samples) {
    Config cfg;
    const ControllerContext ctx = controllerContext(name, cfg, 1e-3);
    auto c = ControllerRegistry::instance().create(name, ctx);
    Measurement y;
    y.a_masses = {0.0, 0.0};
    return timeCalls(
        "update " + name, samples, [&](long k) { sineMeasurement(y, double(k) * 1e-3, 0); },
        [&](long) { return c->update(0.005 * std::sin(2 * M_PI * (y.t + 0.002)), y); });
}

/// One update of the named controller on the car's 4 tables (each table its
/// own law, or the controller's coupled one: the run's createForTables),
/// each table reading the sine 0.1 rad after the one before.
SampleCost timeCarControllerUpdate(const std::string& name, long samples) {
    Config cfg;
    cfg.set("specimen", "car");
    cfg.set("tables", "4");
    const ControllerContext ctx = controllerContext(name, cfg, 1e-3);
    auto c = ControllerRegistry::instance().createForTables(name, ctx, 4);
    Measurement y[4];
    double xr[4], u[4];
    return timeCalls(
        "update " + name + ", car on 4 tables", samples,
        [&](long k) {
            for (int j = 0; j < 4; ++j) {
                sineMeasurement(y[j], double(k) * 1e-3, 0.1 * j);
                xr[j] = 0.005 * std::sin(2 * M_PI * (y[j].t + 0.002) + 0.1 * j);
            }
        },
        [&](long) {
            c->update(xr, y, u);
            return u[0] + u[3];
        });
}

SampleCost timeBridgeStep(int modes, long samples) {
    BridgeParams p;
    p.modesPerSpan = modes;
    ModalBridge bridge(p, 1e-3);
    const double v = 350 / 3.6;
    double x = 0;
    return timeCalls(
        "bridge step 3 x " + std::to_string(modes) + " modes", samples,
        [&](long k) { x = std::fmod(double(k) * 1e-3 * v, bridge.totalLength()); },
        [&](long) {
            bridge.step(52687.0, x);
            return bridge.deflectionAt(x);
        });
}

std::string machine() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

/// The binned values of column `name`, rows 1.. (row 0 has no period before it).
std::vector<DurationHistogram::Bin> columnBins(const TimeSeries& ts, const std::string& name) {
    DurationHistogram h;
    const std::vector<double> v = ts.get(name);
    for (size_t k = 1; k < v.size(); ++k) h.add(v[k]);
    return h.positiveBins();
}

RealtimeCase measureRealtime(const RunBinary& runBinary) {
    RealtimeCase r;
    const std::string dir = scratchPath("vrths_bench_realtime_");
    const ProcessMeasurement child =
        runBinary({"chirp", "--controller", "drc", "--realtime", "on", "--out", dir});
    r.status = child.exitCode == 0 ? RunStatus::Ok : RunStatus::Failed;
    try {
        const nlohmann::ordered_json m = readJsonFile(dir + "/metrics.json");
        if (m.contains("realtime")) r.realtime = JsonObject(m.at("realtime"));
        const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
        r.lateness = columnBins(ts, "wake_lateness");
        r.compute = columnBins(ts, "compute_time");
    } catch (const std::exception&) {  // no run directory: no figures
        r.status = RunStatus::Failed;
    }
    fs::remove_all(dir);
    return r;
}

nlohmann::ordered_json casesJson(const std::vector<BenchMeasurement>& list) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& c : list) {
        JsonObject o;
        o.set("case", c.name).set("engine", c.engine).set("status", statusName(c.status));
        o.set("simulated_s", c.simulated).set("engine_wall_s", c.engineWall);
        o.set("process_wall_s", c.processWall).set("real_time_factor", c.realTimeFactor());
        o.set("repeats", long(c.repeats)).set("engine_wall_s_median", c.engineWallMedian);
        o.set("engine_wall_s_max", c.engineWallMax);
        o.set("integrator_steps", c.steps)
            .set("realizations", c.realizations)
            .set("peak_memory_mb", c.peakMB);
        a.push_back(o.json());
    }
    return a;
}

JsonObject timingJson(const CommandTiming& t) {
    JsonObject o;
    o.set("status", statusName(t.status))
        .set("wall_s", t.fastest)
        .set("wall_s_median", t.median)
        .set("wall_s_max", t.slowest);
    return o;
}

}  // namespace

double RealtimeCase::microseconds(const std::string& duration, const std::string& quantile) const {
    const nlohmann::ordered_json& rt = realtime.json();
    return rt.contains(duration) ? 1e6 * jsonNumber(rt.at(duration), quantile) : NAN;
}

long RealtimeCase::count(const std::string& key) const {
    const double n = jsonNumber(realtime.json(), key);
    return std::isnan(n) ? -1 : long(n);
}

std::string RealtimeCase::scheduler() const {
    const nlohmann::ordered_json& rt = realtime.json();
    return rt.contains("scheduler") && rt.at("scheduler").is_string() ? rt.at("scheduler").get<std::string>()
                                                                      : "?";
}

JsonObject BenchResult::json() const {
    JsonObject j;
    j.set("machine", machine).set("cores", cores);
    j.set("engine_build", engineBuild).set("simbody_version", simbodyVersion);
    JsonObject sj;
    sj.set("repeats", long(repeat))
        .set("sweep", timingJson(sweep))
        .set("sweep_isolated", timingJson(sweepIsolated));
    sj.set("chirp_400s", timingJson(chirp400));
    sj.set("ratio_sweep_to_chirp", sweepToChirp());
    sj.set("ratio_sweep_to_chirp_median", sweepToChirpMedian());
    sj.set("speedup_over_isolated_median", isolatedToInProcessMedian());
    j.set("sweep_throughput", sj);
    j.set("runs", casesJson(runs))
        .set("rate_scaling", casesJson(rateScaling))
        .set("mode_scaling", casesJson(modeScaling));
    JsonObject m;
    for (const SampleCost& s : perSample) {
        JsonObject o;
        o.set("median_us", s.median).set("p99_us", s.p99).set("max_us", s.max);
        o.set("p99_fraction_of_1000hz_period", s.p99FractionOf(1000));
        o.set("p99_fraction_of_4096hz_period", s.p99FractionOf(4096));
        m.set(s.piece, o);
    }
    j.set("per_sample", m);
    JsonObject rt;
    rt.set("case", "chirp drc 20 s at 1 kHz, realtime = on").set("status", statusName(realtime.status));
    rt.set("realtime", realtime.realtime);
    j.set("realtime", rt);
    return j;
}

BenchResult runBench(const BenchOptions& options, const RunBinary& runBinary,
                     const std::function<void(const std::string& text)>& stage) {
    if (options.repeat < 1 || options.repeat > kMaxBenchRepeat)
        throw ConfigError("repeat", std::to_string(options.repeat),
                          "expected an integer from 1 to " + std::to_string(kMaxBenchRepeat));
    if (options.samples < 1)
        throw ConfigError("samples", std::to_string(options.samples), "expected at least 1");
    const int R = options.repeat;
    const auto say = [&stage](const std::string& text) {
        if (stage) stage(text);
    };
    // Each whole-run case R times, the fastest kept.
    const auto measure = [&](const std::string& name, const std::string& engine,
                             const std::vector<std::string>& args) {
        return measureRepeated(runBinary, name, engine, args, R);
    };
    BenchResult b;
    b.repeat = R;
    b.samples = options.samples;
    say("whole runs (" + std::to_string(R) + " each)...");
    for (const char* engine : {"simbody", "reference"}) {
        b.runs.push_back(measure("chirp drc 20 s", engine, {"chirp", "--controller", "drc"}));
        b.runs.push_back(measure("vbi drc default", engine, {"vbi", "--controller", "drc"}));
        // The whole car on its 4 tables (docs/MODEL.md section 14) beside the quarter vehicle.
        b.runs.push_back(measure("vbi drc car, 4 tables", engine,
                                 {"vbi", "--controller", "drc", "--specimen", "car", "--tables", "4"}));
    }
    say("the 200-case sweep against one 400 s chirp (" + std::to_string(R) + " each)...");
    const std::string study = writeScalingStudy();
    b.sweep = timeCommand(runBinary, "sweep", {"sweep", "--study", study, "--workers", "2"}, R);
    b.sweepIsolated = timeCommand(runBinary, "sweep --isolate",
                                  {"sweep", "--study", study, "--workers", "2", "--isolate"}, R);
    b.chirp400 =
        timeCommand(runBinary, "chirp 400 s",
                    {"chirp", "--engine", "reference", "--controller", "drc", "--chirp.duration", "400"}, R);
    fs::remove(study);
    for (const char* engine : {"simbody", "reference"})
        for (const char* rate : {"1000", "2048", "4096"})
            b.rateScaling.push_back(measure(std::string("chirp drc @ ") + rate + " Hz", engine,
                                            {"chirp", "--controller", "drc", "--control.rate_hz", rate}));
    for (const char* engine : {"simbody", "reference"})
        for (const char* n : {"10", "30", "100"})
            b.modeScaling.push_back(measure(std::string("vbi drc, 3 x ") + n + " modes", engine,
                                            {"vbi", "--controller", "drc", "--bridge.modes", n}));

    say("micro-measurements...");
    for (const char* c : {"outer", "drc", "dob"})
        b.perSample.push_back(timeControllerUpdate(c, options.samples));
    for (const char* c : {"none", "outer", "drc", "dob"})
        b.perSample.push_back(timeCarControllerUpdate(c, options.samples));
    for (int m : {10, 30, 100}) b.perSample.push_back(timeBridgeStep(m, options.samples));

    say("the real-time case (a 20 s chirp paced at the wall clock)...");
    b.realtime = measureRealtime(runBinary);

    b.machine = machine();
    b.cores = sysconf(_SC_NPROCESSORS_ONLN);
    const SimbodyBuild& simbody = simbodyBuild();
    b.engineBuild = simbody.build;
    b.simbodyVersion = simbody.version;
    b.simbodyDescription = simbody.describe();
    return b;
}

}  // namespace vrths
