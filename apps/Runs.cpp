#include "Runs.h"

#include "controllers/Controller.h"
#include "controllers/SampledLoop.h"
#include "models/Json.h"
#include "models/Metrics.h"
#include "models/engines/Engines.h"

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
    return kExitOk;
}

int runChirpCommand(const CommandLine& cl) {
    // 1. Validate everything before writing anything.
    const Config& cfg = cl.config;
    const PlantParams plant = PlantParams::fromConfig(cfg);
    const ChirpParams chirp = ChirpParams::fromConfig(cfg);
    const SensorParams sensors = SensorParams::fromConfig(cfg);
    const EngineParams engine = EngineParams::fromConfig(cfg);
    const double maxLag = cfg.getReal("metrics.max_lag");
    const std::string controllerName = cfg.getString("controller");
    ControllerContext ctx;
    ctx.Ts = engine.samplePeriod();
    ctx.config = &cfg;
    ctx.plant = plant;
    std::unique_ptr<Controller> controller = ControllerRegistry::instance().create(controllerName, ctx);
    const long lastSample = std::lround(chirp.duration * engine.rateHz);
    if (lastSample < 1)
        throw ConfigError("chirp.duration", cfg.getString("chirp.duration"),
                          "shorter than one sample period of control.rate_hz");

    // 2. Outputs.
    const std::string dir = outputDir(cl);
    prepareOutputDir(dir);
    writeText(dir + "/config.ini", configIni(cl));

    TimeFunctionReference reference([&chirp](double t) { return chirp.at(t); });
    SampledLoop loop(*controller, reference, sensors, (unsigned long)cfg.getInt("run.seed"),
                     plant.vehicle.massNames());
    Progress progress("chirp " + controllerName + "/" + engine.engine, chirp.duration);
    loop.progress = [&progress](long k, double t) { progress.update(k, t); };

    const EngineStats stats = runEngine(engine, plant, loop, lastSample);
    progress.finish();

    // 3. Whatever was recorded is written, also after a failure.
    const TimeSeries& ts = loop.series();
    ts.writeCsv(dir + "/timeseries.csv");

    JsonObject m;
    m.set("command", "chirp").set("status", stats.status);
    if (!stats.message.empty()) m.set("message", stats.message);
    m.set("controller", controllerName).set("engine", stats.engine);
    m.set("specimen", plant.specimen).set("sensors_noise", sensors.noise);
    m.set("sample_rate_hz", engine.rateHz).set("samples", long(ts.rows()));
    m.set("simulated_time_s", stats.simulatedTime);
    if (ts.rows() >= 2) {
        const auto xm = ts.get("x_table"), xd = ts.get("x_ref");
        m.set("J1_delay_ms", delayJ1(xm, xd, engine.samplePeriod(), maxLag));
        m.set("J2_nrms_percent", nrmsJ2(xm, xd));
        m.set("J3_peak_percent", peakJ3(xm, xd));
        m.set("max_abs_x_ref", maxAbs(xd)).set("max_abs_x_table", maxAbs(xm));
        m.set("max_abs_p_load", maxAbs(ts.get("p_load")));
    }
    m.set("valve_saturation_count", loop.valveSaturatedSamples());
    m.set("valve_clamped_evaluations", stats.clampedEvaluations);
    m.set("integrator_steps", stats.steps).set("realizations", stats.realizations);
    m.set("wall_time_s", stats.wallSeconds);
    m.set("real_time_factor", stats.wallSeconds > 0 ? stats.simulatedTime / stats.wallSeconds : 0.0);
    m.write(dir + "/metrics.json");

    if (stats.status != "ok") {
        std::fprintf(stderr, "vrths: chirp stopped at t = %.4f s: %s (recorded samples kept in %s)\n",
                     stats.simulatedTime, stats.message.c_str(), dir.c_str());
        return kExitStopped;
    }
    std::printf("chirp %s/%s: J1 %.2f ms, J2 %.2f %%, J3 %.2f %%, %ld samples, %.2f s wall -> %s\n",
                controllerName.c_str(), stats.engine.c_str(), delayJ1(ts.get("x_table"), ts.get("x_ref"),
                engine.samplePeriod(), maxLag), nrmsJ2(ts.get("x_table"), ts.get("x_ref")),
                peakJ3(ts.get("x_table"), ts.get("x_ref")), long(ts.rows()), stats.wallSeconds, dir.c_str());
    return kExitOk;
}

}  // namespace vrths
