#include "Runs.h"

#include "RenderCommands.h"
#include "RunSupport.h"
#include "bridge/ModalBridge.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/DesignReport.h"
#include "models/FrequencyMetrics.h"
#include "models/Metrics.h"

#include <cmath>
#include <optional>
#include <cstdio>
#include <stdexcept>

namespace vrths {

namespace {

/// The fields every run's metrics.json starts with.
JsonObject runMetrics(const std::string& command, const RunSetup& setup, const LoopResult& run) {
    JsonObject m;
    m.set("command", command).set("status", run.stats.status);
    if (!run.stats.message.empty()) m.set("message", run.stats.message);
    addStopRecord(m, run.stop);
    m.set("controller", setup.controllerName).set("engine", run.stats.engine);
    m.set("specimen", setup.plant.specimen).set("sensors_noise", setup.sensors.noise);
    m.set("sample_rate_hz", setup.engine.rateHz).set("samples", long(run.series.rows()));
    m.set("simulated_time_s", run.stats.simulatedTime);
    return m;
}

void addEngineCounts(JsonObject& m, const RunSetup& setup, const LoopResult& run) {
    const EngineStats& stats = run.stats;
    m.set("valve_saturation_count", run.saturated);
    m.set("valve_clamped_evaluations", stats.clampedEvaluations);
    if (setup.faults.dropProbability > 0) m.set("dropped_samples", run.dropped);
    if (setup.faults.overrunProbability > 0) m.set("controller_overruns", run.overruns);
    m.set("integrator_steps", stats.steps).set("realizations", stats.realizations);
    m.set("wall_time_s", stats.wallSeconds);
    m.set("real_time_factor", stats.wallSeconds > 0 ? stats.simulatedTime / stats.wallSeconds : 0.0);
}

int reportStop(const char* command, const LoopResult& run, const std::string& dir) {
    std::fprintf(stderr, "vrths: %s stopped at t = %.4f s (%s): %s (recorded samples kept in %s)\n", command,
                 run.stats.simulatedTime, run.stats.status.c_str(), run.stats.message.c_str(), dir.c_str());
    return exitStatusFor(run.stats.status);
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
    std::printf("%-12s %s\n", kStandardController,
                "(vbi only) the standard RTHS model: table transfer function 1, wheel set on the track");
    std::printf("%-12s %s\n", kStandardSampledController,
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
    const long lastSample =
        lastSampleOf(chirp.duration, setup.engine.rateHz, "chirp.duration", cfg.getString("chirp.duration"));
    warn(setup.controller->checkReference(chirp.f1));
    std::optional<RenderOptions> render;
    if (cl.render) render = renderOptionsFromCommandLine(cl);  // validated before any output

    // 2. Outputs: config.ini, then the rows stream to timeseries.csv.part.
    const std::string dir = outputDir(cl);
    prepareOutputDir(dir);
    writeFileAtomically(dir + "/config.ini", configIni(cl));
    CsvStream csv(dir + "/timeseries.csv");
    Progress progress("chirp " + setup.controllerName + "/" + setup.engine.engine, chirp.duration);
    const LoopResult run = runChirpLoop(setup, chirp, setup.plant, (unsigned long)cfg.getInt("run.seed"),
                                        lastSample, &csv, &progress);
    // 3. Whatever was recorded is kept, also after a trip or a signal.
    csv.commit();

    const TimeSeries& ts = run.series;
    JsonObject m = runMetrics("chirp", setup, run);
    const TrackingErrors e = trackingErrors(ts, setup.engine.samplePeriod(), maxLag);
    if (ts.rows() >= 2) {
        const auto xm = ts.get("x_table"), xd = ts.get("x_ref");
        m.set("J1_delay_ms", e.J1).set("J2_nrms_percent", e.J2).set("J3_peak_percent", e.J3);
        // Frequency-domain evaluation index over the chirp's band (MODEL.md
        // section 9); a run stopped within its first samples has no content there.
        try {
            const FrequencyEvaluation fei =
                frequencyEvaluationIndex(xm, xd, setup.engine.samplePeriod(), chirp.f0, chirp.f1);
            JsonObject f;
            f.set("amplitude", fei.amplitude).set("phase_deg", fei.phaseDeg);
            f.set("equivalent_frequency_hz", fei.equivalentFrequency).set("delay_ms", fei.delayMs);
            m.set("FEI", f);
            m.set("FEI_amplitude", fei.amplitude).set("FEI_phase_deg", fei.phaseDeg).set("FEI_delay_ms", fei.delayMs);
        } catch (const std::invalid_argument& ex) {
            if (run.stats.status == "ok") throw;
            m.set("FEI_unavailable", ex.what());
        }
        m.set("tracking_indicator_m2", trackingIndicator(xm, xd));
        m.set("max_abs_x_ref", maxAbs(xd)).set("max_abs_x_table", maxAbs(xm));
        m.set("max_abs_p_load", maxAbs(ts.get("p_load")));
    }
    addEngineCounts(m, setup, run);
    m.write(dir + "/metrics.json");

    if (run.stats.status != "ok") return reportStop("chirp", run, dir);
    std::printf("chirp %s/%s: J1 %.2f ms, J2 %.2f %%, J3 %.2f %%, %ld samples, %.2f s wall -> %s\n",
                setup.controllerName.c_str(), run.stats.engine.c_str(), e.J1, e.J2, e.J3, long(ts.rows()),
                run.stats.wallSeconds, dir.c_str());
    return render ? renderRunDirectory(*render, dir) : kExitOk;
}

int runVbiCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;
    RunSetup setup(cfg, true);
    StandardVbiSetup vbi;
    vbi.bridge = BridgeParams::fromConfig(cfg);
    vbi.vbi = VbiParams::fromConfig(cfg);
    vbi.irregularity = TrackIrregularityParams::fromConfig(cfg);
    const ModalBridge bridge(vbi.bridge, setup.engine.samplePeriod());  // validates
    const double duration = vbi.vbi.duration(bridge.totalLength());
    const long lastSample = lastSampleOf(duration, setup.engine.rateHz, "run.speed_kmh", cfg.getString("run.speed_kmh"));
    const unsigned long seed = (unsigned long)cfg.getInt("run.seed");
    const bool compare = cl.compareStandard && setup.controllerName != kStandardController;
    std::unique_ptr<RunSetup> standardSetup;
    if (compare) {
        Config standardCfg = cfg;
        standardCfg.set("controller", kStandardController);
        standardSetup = std::make_unique<RunSetup>(standardCfg, true);
    }
    std::optional<RenderOptions> render;
    if (cl.render) render = renderOptionsFromCommandLine(cl);  // validated before any output

    const std::string dir = outputDir(cl);
    prepareOutputDir(dir);
    writeFileAtomically(dir + "/config.ini", configIni(cl));

    LoopResult run;
    {
        CsvStream csv(dir + "/timeseries.csv");
        Progress progress("vbi " + setup.controllerName + "/" + setup.engine.engine, duration);
        run = runVbiLoop(setup, vbi, setup.plant, seed, lastSample, &csv, &progress);
        csv.commit();
    }
    const TimeSeries& ts = run.series;
    JsonObject m = runMetrics("vbi", setup, run);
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
        if (ts.column("a_train_carbody_max") >= 0)  // train = vehicles
            m.set("max_train_carbody_acceleration_m_s2", maxAbs(ts.get("a_train_carbody_max")));
    }
    std::string status = run.stats.status;
    if (compare && status == "ok") {
        const std::string sdir = dir + "/standard";
        prepareOutputDir(sdir);
        CsvStream csv(sdir + "/timeseries.csv");
        Progress progress("vbi standard/" + setup.engine.engine, duration);
        const LoopResult standard = runVbiLoop(*standardSetup, vbi, setup.plant, seed, lastSample, &csv, &progress);
        csv.commit();
        JsonObject c;
        c.set("status", standard.stats.status);
        addStopRecord(c, standard.stop);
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
            // The comparison is incomplete: the run's status says why.
            status = standard.stats.status == "ok" ? "interlock" : standard.stats.status;
            m.set("status", status).set("message", "standard model: " + standard.stats.message);
        }
        c.set("wall_time_s", standard.stats.wallSeconds);
        m.set("standard", c);
    }
    addEngineCounts(m, setup, run);
    m.write(dir + "/metrics.json");
    if (run.stats.status != "ok") return reportStop("vbi", run, dir);
    if (status != "ok") {
        std::fprintf(stderr, "vrths: the standard model for --compare-standard stopped (%s)\n", status.c_str());
        return exitStatusFor(status);
    }
    std::printf("vbi %s/%s: %.0f km/h, %ld samples, max midspan %.3f mm, %.2f s wall -> %s\n",
                setup.controllerName.c_str(), run.stats.engine.c_str(), vbi.vbi.speed * 3.6, long(ts.rows()),
                ts.rows() ? 1e3 * maxAbs(ts.get("midspan_1")) : 0.0, run.stats.wallSeconds, dir.c_str());
    return render ? renderRunDirectory(*render, dir) : kExitOk;
}

}  // namespace vrths
