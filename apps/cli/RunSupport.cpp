#include "RunSupport.h"

#include "apps/engines/SampledStandard.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "bridge/ModalBridge.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/loop/Interrupt.h"
#include "controllers/NoneController.h"
#include "models/Metrics.h"

namespace fs = std::filesystem;

namespace vrths {

const char* const kStandardController = "standard";
const char* const kStandardSampledController = "standard-sampled";

int exitStatusFor(const std::string& status) {
    if (status == "ok") return kExitOk;
    if (status == "interlock") return kExitStopped;
    if (status == "interrupted") return 128 + (interruptSignal() ? interruptSignal() : 2);
    return kExitError;
}

RunSetup::RunSetup(const Config& cfg, bool allowStandard) {
    plant = PlantParams::fromConfig(cfg);
    sensors = SensorParams::fromConfig(cfg);
    engine = EngineParams::fromConfig(cfg);
    limits = LimitParams::fromConfig(cfg);
    faults = FaultParams::fromConfig(cfg);
    controllerName = cfg.getString("controller");
    ctx.Ts = engine.samplePeriod();
    ctx.config = &cfg;
    ctx.plant = plant;
    if (controllerName == kStandardController || controllerName == kStandardSampledController) {
        if (controllerName == kStandardSampledController && engine.engine != "reference")
            throw ConfigError("engine", engine.engine, "the standard-sampled model runs on the reference engine only");
        if (!allowStandard)
            throw ConfigError("controller", controllerName,
                              "the standard model is a vehicle-bridge coupling (vrths vbi), not a table "
                              "controller");
        return;
    }
    controller = makeController();
}

std::unique_ptr<Controller> RunSetup::makeController() const {
    return ControllerRegistry::instance().create(controllerName, ctx);
}

long lastSampleOf(double duration, double rateHz, const std::string& key, const std::string& value) {
    const double samples = duration * rateHz;
    if (!std::isfinite(samples) || samples > 1e8)
        throw ConfigError(key, value,
                          "gives more than 1e8 samples at control.rate_hz (the rows are kept in memory)");
    const long last = std::lround(samples);
    if (last < 1) throw ConfigError(key, value, "shorter than one sample period of control.rate_hz");
    return last;
}

Progress::Progress(std::string label, double endTime, bool enabled)
    : m_label(std::move(label)),
      m_end(endTime),
      m_enabled(enabled),
      m_start(Clock::now()),
      m_tty(isatty(2)) {}

void Progress::update(long k, double t) {
    if (!m_enabled || k % 64 != 0) return;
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

void Progress::finish() {
    if (m_printed && m_tty) std::fprintf(stderr, "\n");
    m_printed = false;
}

namespace {

LoopResult collect(const SampledLoop& loop, EngineStats stats) {
    LoopResult r;
    r.series = loop.series();
    r.stats = std::move(stats);
    r.stop = loop.stop();
    r.saturated = loop.valveSaturatedSamples();
    r.dropped = loop.droppedSamples();
    r.overruns = loop.overruns();
    return r;
}

void attach(SampledLoop& loop, CsvStream* stream, Progress* progress) {
    loop.streamTo(stream);
    if (progress) loop.progress = [progress](long k, double t) { progress->update(k, t); };
}

/// The track under the wheel seen by the standard model (no controller).
class StandardTrack : public ReferenceSource {
public:
    double reference(long, double, const Measurement& y) override { return y.x_table; }
};

}  // namespace

LoopResult runChirpLoop(const RunSetup& setup, const ChirpParams& chirp, const PlantParams& simulated,
                        unsigned long seed, long lastSample, CsvStream* stream, Progress* progress,
                        Controller* controller) {
    TimeFunctionReference reference([&chirp](double t) { return chirp.at(t); });
    Controller& law = controller ? *controller : *setup.controller;
    SampledLoop loop(law, reference, setup.sensors, seed, simulated.vehicle.massNames());
    loop.setLimits(setup.limits);
    loop.setFaults(setup.faults);
    attach(loop, stream, progress);
    EngineStats stats = runEngine(setup.engine, simulated, loop, lastSample);
    if (progress) progress->finish();
    return collect(loop, std::move(stats));
}

LoopResult runVbiLoop(const RunSetup& setup, const StandardVbiSetup& vbi, const PlantParams& simulated,
                      unsigned long seed, long lastSample, CsvStream* stream, Progress* progress,
                      Controller* controller) {
    Controller* law = controller ? controller : setup.controller.get();
    LoopResult r;
    if (!law && setup.controllerName == kStandardSampledController) {
        // Ideal table with the sampled RTHS bridge substructure; ideal sensors.
        NoneController none;
        SensorParams ideal = setup.sensors;
        ideal.noise = false;
        VbiSubstructure substructure(vbi.bridge, vbi.vbi, simulated, vbi.irregularity,
                                     setup.engine.samplePeriod());
        SampledLoop loop(none, substructure, ideal, seed, simulated.vehicle.massNames());
        attach(loop, stream, progress);
        EngineStats stats = runSampledStandardEngine(setup.engine, simulated, loop, lastSample);
        r = collect(loop, std::move(stats));
    } else if (!law) {
        // The standard model: ideal sensors, no table and so no limits (it is
        // the reference solution); numerical checks and stop requests stay.
        NoneController none;
        StandardTrack track;
        SensorParams ideal = setup.sensors;
        ideal.noise = false;
        SampledLoop loop(none, track, ideal, seed, simulated.vehicle.massNames());
        attach(loop, stream, progress);
        EngineStats stats = runStandardEngine(setup.engine, simulated, vbi, loop, lastSample);
        r = collect(loop, std::move(stats));
    } else {
        VbiSubstructure substructure(vbi.bridge, vbi.vbi, simulated, vbi.irregularity,
                                     setup.engine.samplePeriod());
        SampledLoop loop(*law, substructure, setup.sensors, seed, simulated.vehicle.massNames());
        loop.setLimits(setup.limits);
        loop.setFaults(setup.faults);
        attach(loop, stream, progress);
        EngineStats stats = runEngine(setup.engine, simulated, loop, lastSample);
        r = collect(loop, std::move(stats));
    }
    if (progress) progress->finish();
    return r;
}

TrackingErrors trackingErrors(const TimeSeries& ts, double Ts, double maxLag) {
    TrackingErrors e;
    if (ts.rows() < 2) return e;
    const auto xm = ts.get("x_table"), xd = ts.get("x_ref");
    e.J1 = delayJ1(xm, xd, Ts, maxLag);
    e.J2 = nrmsJ2(xm, xd);
    e.J3 = peakJ3(xm, xd);
    return e;
}

void addStopRecord(JsonObject& m, const std::optional<LoopStop>& stop) {
    if (!stop) return;
    JsonObject s;
    if (stop->status == "interrupted") {
        s.set("signal", stop->reason).set("sample", stop->sample).set("time_s", stop->time);
        m.set("interrupted", s);
        return;
    }
    s.set("limit", stop->reason);
    if (!stop->quantity.empty()) s.set("quantity", stop->quantity);
    s.set("sample", stop->sample).set("time_s", stop->time);
    if (!stop->quantity.empty()) s.set("value", stop->value);  // null when not finite
    if (std::isfinite(stop->threshold)) s.set("threshold", stop->threshold);
    s.set("message", stop->message);
    m.set("interlock", s);
}

void prepareOutputDir(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw ConfigError("out", dir, "cannot create the directory");
}

std::string outputDir(const CommandLine& cl) { return cl.out.empty() ? "runs/" + cl.command : cl.out; }

void warn(const std::string& text) {
    if (!text.empty()) std::fprintf(stderr, "vrths: warning: %s\n", text.c_str());
}

}  // namespace vrths
