#include "Runs.h"

#include "bridge/ModalBridge.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/Controller.h"
#include "controllers/DesignReport.h"
#include "controllers/NoneController.h"
#include "controllers/SampledLoop.h"
#include "models/FrequencyMetrics.h"
#include "models/Json.h"
#include "models/Metrics.h"
#include "models/engines/Engines.h"
#include "models/engines/SampledStandard.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace fs = std::filesystem;

namespace vrths {

namespace {

constexpr const char* kStandard = "standard";
constexpr const char* kStandardSampled = "standard-sampled";

/// Progress on stderr for runs longer than about a second: one line that
/// rewrites itself on a terminal, a line per 10 % otherwise.
class Progress {
public:
    Progress(std::string label, double endTime)
        : m_label(std::move(label)), m_end(endTime), m_start(Clock::now()), m_tty(isatty(2)) {}
    void update(long k, double t) {
        if (k % 64 != 0) return;
        const double wall = std::chrono::duration<double>(Clock::now() - m_start).count();
        if (wall < 1.0) return;
        const int percent = int(100.0 * t / m_end);
        if (m_tty) {
            if (wall - m_lastPrint < 0.25) return;
            std::fprintf(stderr, "\r%s: t = %.2f / %.2f s (%3d %%), %.1f s wall", m_label.c_str(), t, m_end,
                         percent, wall);
        } else {
            if (percent / 10 <= m_lastDecile) return;
            m_lastDecile = percent / 10;
            std::fprintf(stderr, "%s: t = %.2f / %.2f s (%d %%)\n", m_label.c_str(), t, m_end, percent);
        }
        m_lastPrint = wall;
        m_printed = true;
    }
    void finish() {
        if (m_printed && m_tty) std::fprintf(stderr, "\n");
    }

private:
    using Clock = std::chrono::steady_clock;
    std::string m_label;
    double m_end;
    Clock::time_point m_start;
    bool m_tty;
    double m_lastPrint = -1;
    int m_lastDecile = -1;
    bool m_printed = false;
};

std::string outputDir(const CommandLine& cl) { return cl.out.empty() ? "runs/" + cl.command : cl.out; }

/// Creates the output directory; a bad path is bad input (exit 2).
void prepareOutputDir(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw ConfigError("out", dir, "cannot create the directory");
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path);
}

/// Everything a run needs from the configuration, validated up front.
struct RunSetup {
    PlantParams plant;
    SensorParams sensors;
    EngineParams engine;
    std::string controllerName;
    ControllerContext ctx;
    std::unique_ptr<Controller> controller;  // null for the standard models

    explicit RunSetup(const Config& cfg, bool allowStandard) {
        plant = PlantParams::fromConfig(cfg);
        sensors = SensorParams::fromConfig(cfg);
        engine = EngineParams::fromConfig(cfg);
        controllerName = cfg.getString("controller");
        ctx.Ts = engine.samplePeriod();
        ctx.config = &cfg;
        ctx.plant = plant;
        if (controllerName == kStandard || controllerName == kStandardSampled) {
            if (controllerName == kStandardSampled && engine.engine != "reference")
                throw ConfigError("engine", engine.engine,
                                  "the standard-sampled model runs on the reference engine only");
            if (!allowStandard)
                throw ConfigError("controller", controllerName,
                                  "the standard model is a vehicle-bridge coupling (vrths vbi), not a table "
                                  "controller");
            return;
        }
        controller = ControllerRegistry::instance().create(controllerName, ctx);
    }
};

/// The fields every run's metrics.json starts with.
JsonObject runMetrics(const std::string& command, const RunSetup& setup, const EngineStats& stats,
                      const TimeSeries& ts) {
    JsonObject m;
    m.set("command", command).set("status", stats.status);
    if (!stats.message.empty()) m.set("message", stats.message);
    m.set("controller", setup.controllerName).set("engine", stats.engine);
    m.set("specimen", setup.plant.specimen).set("sensors_noise", setup.sensors.noise);
    m.set("sample_rate_hz", setup.engine.rateHz).set("samples", long(ts.rows()));
    m.set("simulated_time_s", stats.simulatedTime);
    return m;
}

void addEngineCounts(JsonObject& m, const EngineStats& stats, long saturatedSamples) {
    m.set("valve_saturation_count", saturatedSamples);
    m.set("valve_clamped_evaluations", stats.clampedEvaluations);
    m.set("integrator_steps", stats.steps).set("realizations", stats.realizations);
    m.set("wall_time_s", stats.wallSeconds);
    m.set("real_time_factor", stats.wallSeconds > 0 ? stats.simulatedTime / stats.wallSeconds : 0.0);
}

int reportStop(const char* command, const EngineStats& stats, const std::string& dir) {
    std::fprintf(stderr, "vrths: %s stopped at t = %.4f s: %s (recorded samples kept in %s)\n", command,
                 stats.simulatedTime, stats.message.c_str(), dir.c_str());
    return kExitStopped;
}

void warn(const std::string& text) {
    if (!text.empty()) std::fprintf(stderr, "vrths: warning: %s\n", text.c_str());
}

}  // namespace

std::string configIni(const CommandLine& cl) {
    std::string head;
    for (const auto& p : cl.plugins)
        head += "# written with --plugin " + p + " (pass it again to reproduce this run)\n";
    return head + cl.config.toIni();
}

int listControllersCommand(const CommandLine&) {
    for (const auto& c : ControllerRegistry::instance().all())
        std::printf("%-12s %s\n", c.name.c_str(), c.description.c_str());
    std::printf("%-12s %s\n", kStandard,
                "(vbi only) the standard RTHS model: table transfer function 1, wheel set on the track");
    std::printf("%-12s %s\n", kStandardSampled,
                "(vbi only, reference engine) ideal table with the sampled RTHS coupling of the bridge");
    return kExitOk;
}

int designCommand(const CommandLine& cl) {
    const RunSetup setup(cl.config, false);
    std::printf("%s\n", designReport(setup.controllerName, setup.ctx).str().c_str());
    return kExitOk;
}

int runChirpCommand(const CommandLine& cl) {
    // 1. Validate everything before writing anything.
    const Config& cfg = cl.config;
    RunSetup setup(cfg, false);
    const ChirpParams chirp = ChirpParams::fromConfig(cfg);
    const double maxLag = cfg.getReal("metrics.max_lag");
    const long lastSample = std::lround(chirp.duration * setup.engine.rateHz);
    if (lastSample < 1)
        throw ConfigError("chirp.duration", cfg.getString("chirp.duration"),
                          "shorter than one sample period of control.rate_hz");
    warn(setup.controller->checkReference(chirp.f1));

    // 2. Outputs.
    const std::string dir = outputDir(cl);
    prepareOutputDir(dir);
    writeText(dir + "/config.ini", configIni(cl));

    TimeFunctionReference reference([&chirp](double t) { return chirp.at(t); });
    SampledLoop loop(*setup.controller, reference, setup.sensors, (unsigned long)cfg.getInt("run.seed"),
                     setup.plant.vehicle.massNames());
    Progress progress("chirp " + setup.controllerName + "/" + setup.engine.engine, chirp.duration);
    loop.progress = [&progress](long k, double t) { progress.update(k, t); };
    const EngineStats stats = runEngine(setup.engine, setup.plant, loop, lastSample);
    progress.finish();

    // 3. Whatever was recorded is written, also after a failure.
    const TimeSeries& ts = loop.series();
    ts.writeCsv(dir + "/timeseries.csv");
    JsonObject m = runMetrics("chirp", setup, stats, ts);
    double J1 = 0, J2 = 0, J3 = 0;
    if (ts.rows() >= 2) {
        const auto xm = ts.get("x_table"), xd = ts.get("x_ref");
        J1 = delayJ1(xm, xd, setup.engine.samplePeriod(), maxLag);
        J2 = nrmsJ2(xm, xd);
        J3 = peakJ3(xm, xd);
        m.set("J1_delay_ms", J1).set("J2_nrms_percent", J2).set("J3_peak_percent", J3);
        // Frequency-domain evaluation index over the chirp's band (MODEL.md section 9).
        const FrequencyEvaluation fei =
            frequencyEvaluationIndex(xm, xd, setup.engine.samplePeriod(), chirp.f0, chirp.f1);
        JsonObject f;
        f.set("amplitude", fei.amplitude).set("phase_deg", fei.phaseDeg);
        f.set("equivalent_frequency_hz", fei.equivalentFrequency).set("delay_ms", fei.delayMs);
        m.set("FEI", f);
        m.set("FEI_amplitude", fei.amplitude).set("FEI_phase_deg", fei.phaseDeg).set("FEI_delay_ms", fei.delayMs);
        m.set("tracking_indicator_m2", trackingIndicator(xm, xd));
        m.set("max_abs_x_ref", maxAbs(xd)).set("max_abs_x_table", maxAbs(xm));
        m.set("max_abs_p_load", maxAbs(ts.get("p_load")));
    }
    addEngineCounts(m, stats, loop.valveSaturatedSamples());
    m.write(dir + "/metrics.json");

    if (stats.status != "ok") return reportStop("chirp", stats, dir);
    std::printf("chirp %s/%s: J1 %.2f ms, J2 %.2f %%, J3 %.2f %%, %ld samples, %.2f s wall -> %s\n",
                setup.controllerName.c_str(), stats.engine.c_str(), J1, J2, J3, long(ts.rows()),
                stats.wallSeconds, dir.c_str());
    return kExitOk;
}

namespace {

/// The track under the wheel seen by the standard model (no controller).
class StandardTrack : public ReferenceSource {
public:
    double reference(long, double, const Measurement& y) override { return y.x_table; }
};

struct VbiRun {
    TimeSeries series;
    EngineStats stats;
    long saturated = 0;
};

VbiRun runVbi(const RunSetup& setup, const StandardVbiSetup& vbi, unsigned long seed, long lastSample,
              const std::string& label, double duration) {
    VbiRun r;
    Progress progress(label, duration);
    if (setup.controllerName == kStandardSampled) {
        // Ideal table, sampled numerical substructure; ideal sensors.
        NoneController none;
        SensorParams ideal = setup.sensors;
        ideal.noise = false;
        VbiSubstructure substructure(vbi.bridge, vbi.vbi, setup.plant, vbi.irregularity,
                                     setup.engine.samplePeriod());
        SampledLoop loop(none, substructure, ideal, seed, setup.plant.vehicle.massNames());
        loop.progress = [&progress](long k, double t) { progress.update(k, t); };
        r.stats = runSampledStandardEngine(setup.engine, setup.plant, loop, lastSample);
        r.series = loop.series();
    } else if (!setup.controller) {
        // The standard model: sensors are ideal (it is the reference solution).
        NoneController none;
        StandardTrack track;
        SensorParams ideal = setup.sensors;
        ideal.noise = false;
        SampledLoop loop(none, track, ideal, seed, setup.plant.vehicle.massNames());
        loop.progress = [&progress](long k, double t) { progress.update(k, t); };
        r.stats = runStandardEngine(setup.engine, setup.plant, vbi, loop, lastSample);
        r.series = loop.series();
    } else {
        VbiSubstructure substructure(vbi.bridge, vbi.vbi, setup.plant, vbi.irregularity,
                                     setup.engine.samplePeriod());
        SampledLoop loop(*setup.controller, substructure, setup.sensors, seed, setup.plant.vehicle.massNames());
        loop.progress = [&progress](long k, double t) { progress.update(k, t); };
        r.stats = runEngine(setup.engine, setup.plant, loop, lastSample);
        r.series = loop.series();
        r.saturated = loop.valveSaturatedSamples();
    }
    progress.finish();
    return r;
}

}  // namespace

int runVbiCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;
    RunSetup setup(cfg, true);
    StandardVbiSetup vbi;
    vbi.bridge = BridgeParams::fromConfig(cfg);
    vbi.vbi = VbiParams::fromConfig(cfg);
    vbi.irregularity = TrackIrregularityParams::fromConfig(cfg);
    const ModalBridge bridge(vbi.bridge, setup.engine.samplePeriod());  // validates
    const double duration = vbi.vbi.duration(bridge.totalLength());
    const long lastSample = std::lround(duration * setup.engine.rateHz);
    const unsigned long seed = (unsigned long)cfg.getInt("run.seed");
    const bool compare = cl.compareStandard && setup.controllerName != kStandard;
    std::unique_ptr<RunSetup> standardSetup;
    if (compare) {
        Config standardCfg = cfg;
        standardCfg.set("controller", kStandard);
        standardSetup = std::make_unique<RunSetup>(standardCfg, true);
    }

    const std::string dir = outputDir(cl);
    prepareOutputDir(dir);
    writeText(dir + "/config.ini", configIni(cl));

    const VbiRun run = runVbi(setup, vbi, seed, lastSample, "vbi " + setup.controllerName + "/" + setup.engine.engine,
                              duration);
    run.series.writeCsv(dir + "/timeseries.csv");
    const TimeSeries& ts = run.series;
    JsonObject m = runMetrics("vbi", setup, run.stats, ts);
    m.set("speed_kmh", vbi.vbi.speed * 3.6).set("bridge_length_m", bridge.totalLength());
    m.set("load", cfg.getString("load")).set("irregularity", cfg.getString("irregularity"));
    m.set("bridge_frequencies_hz", bridge.naturalFrequenciesHz());
    if (ts.rows() >= 2) {
        std::vector<double> maxMid;
        for (const auto& name : midspanColumns(bridge.numSpans())) maxMid.push_back(maxAbs(ts.get(name)));
        m.set("max_midspan_deflection_m", maxMid);
        const auto names = setup.plant.vehicle.massNames();
        if (setup.plant.numMasses() > 0)
            m.set("max_carbody_acceleration_m_s2", maxAbs(ts.get("a_" + names.back())));
        m.set("max_abs_x_table", maxAbs(ts.get("x_table")));
        m.set("max_F_I_N", maxAbs(ts.get("F_I")));
    }
    int status = run.stats.status == "ok" ? kExitOk : kExitStopped;
    if (compare && status == kExitOk) {
        const VbiRun standard = runVbi(*standardSetup, vbi, seed, lastSample,
                                       "vbi standard/" + setup.engine.engine, duration);
        const std::string sdir = dir + "/standard";
        prepareOutputDir(sdir);
        standard.series.writeCsv(sdir + "/timeseries.csv");
        JsonObject c;
        c.set("status", standard.stats.status);
        if (standard.stats.status == "ok" && standard.series.rows() == ts.rows()) {
            const auto xm = ts.get("x_table"), xs = standard.series.get("x_table");
            c.set("wheelset_nrms_error_percent", nrmsJ2(xm, xs));
            c.set("wheelset_peak_error_percent", peakJ3(xm, xs));
            c.set("wheelset_delay_ms", delayJ1(xm, xs, setup.engine.samplePeriod(), cfg.getReal("metrics.max_lag")));
            c.set("max_abs_x_wheelset_standard_m", maxAbs(xs));
            m.set("wheelset_nrms_error_percent", nrmsJ2(xm, xs));
            m.set("wheelset_peak_error_percent", peakJ3(xm, xs));
        } else {
            c.set("message", standard.stats.message);
            status = kExitStopped;
        }
        c.set("wall_time_s", standard.stats.wallSeconds);
        m.set("standard", c);
    }
    addEngineCounts(m, run.stats, run.saturated);
    m.write(dir + "/metrics.json");
    if (run.stats.status != "ok") return reportStop("vbi", run.stats, dir);
    if (status != kExitOk) {
        std::fprintf(stderr, "vrths: the standard model for --compare-standard failed\n");
        return status;
    }
    std::printf("vbi %s/%s: %.0f km/h, %ld samples, max midspan %.3f mm, %.2f s wall -> %s\n",
                setup.controllerName.c_str(), run.stats.engine.c_str(), vbi.vbi.speed * 3.6, long(ts.rows()),
                ts.rows() ? 1e3 * maxAbs(ts.get("midspan_1")) : 0.0, run.stats.wallSeconds, dir.c_str());
    return kExitOk;
}

}  // namespace vrths
