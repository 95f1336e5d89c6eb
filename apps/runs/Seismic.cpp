#include "Seismic.h"

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "MatFile.h"
#include "bridge/SeismicFrame.h"
#include "controllers/Controller.h"
#include "controllers/PiLeadController.h"
#include "controllers/loop/Interrupt.h"
#include "models/Numbers.h"
#include "models/Parameters.h"

namespace vrths {

namespace {

std::string text(double v, int digits = 17) {
    std::ostringstream o;
    o.precision(digits);
    o << v;
    return o.str();
}

}  // namespace

Config withSeismicDefaults(Config cfg, const std::set<std::string>& given) {
    cfg = withBenchmarkRateByDefault(std::move(cfg), given);
    const std::optional<double> rate = readReal(cfg.getString("control.rate_hz"));
    const double rateHz = rate && *rate > 0 ? *rate : 4096.0;
    const std::pair<const char*, std::string> defaults[] = {
        {"controller", "pi-lead"},
        {"actuator.model", "benchmark"},
        {"specimen", "spring"},
        {"sensors.displacement_rms", text(std::sqrt(kBenchmarkDisplacementNoiseCov * rateHz), 12)},
        {"sensors.force_rms", text(std::sqrt(kBenchmarkForceNoiseCov * rateHz), 12)}};
    for (const auto& [key, value] : defaults)
        if (!given.count(key)) cfg.set(key, value);
    return cfg;
}

SeismicParams seismicParamsOf(const Config& cfg) {
    SeismicParams params = SeismicParams::fromConfig(cfg);
    const SpringParams spring = PlantParams::fromConfig(cfg).spring;
    params.physical.mass = spring.mass;
    params.physical.stiffness = spring.stiffness;
    params.physical.dampingRatio = spring.dampingRatio;
    return params;
}

namespace {

/// The substructure the keys ask for (seismic.force, seismic.integration)
/// with the benchmark's one-sample force delay or `forceDelay`.
SeismicSubstructure substructureOf(const SeismicParams& params, double Ts, int forceDelay) {
    const FramePartition partition = params.frame();
    if (partition.whole.M.rows() < 3)
        throw ConfigError("seismic.frame_file", params.frameFile, "the criteria need three floors or more");
    SeismicSubstructure::Options options;
    options.forceDelay = forceDelay;
    options.differenceForce = params.force == "difference";
    options.rk4 = params.integration == "rk4";
    options.part = params.physical;
    return SeismicSubstructure(partition, params.groundMotion(), Ts, options);
}

/// peak_x_n_i, peak_x_ref_i of every floor i (metrics.json's order).
std::vector<std::pair<std::string, double>> floorPeaksOf(const SeismicSubstructure& sub) {
    const std::vector<double>& peaks = sub.floorPeaks();
    const size_t n = peaks.size() / 2;
    std::vector<std::pair<std::string, double>> out;
    for (size_t i = 0; i < n; ++i) {
        out.push_back({"peak_x_n_" + std::to_string(i + 1), peaks[i]});
        out.push_back({"peak_x_ref_" + std::to_string(i + 1), peaks[n + i]});
    }
    return out;
}

}  // namespace

SeismicRun runIdealSeismic(const SeismicParams& params, const SeismicRunOptions& options) {
    if (!(options.rateHz > 0) || !std::isfinite(options.rateHz))
        throw ConfigError("control.rate_hz", std::to_string(options.rateHz), "must be positive");
    if (options.forceDelay != 0 && options.forceDelay != 1)
        throw ConfigError("force delay", std::to_string(options.forceDelay), "expected 0 or 1 samples");
    SeismicRun run;
    run.Ts = 1.0 / options.rateHz;
    SeismicSubstructure sub = substructureOf(params, run.Ts, options.forceDelay);
    const GroundMotion ground = params.groundMotion();
    // The substructure's signals are a_g, f_frame, x_n_1..n, x_ref_1..n.
    std::vector<std::string> columns = {"t", "a_g", "x_target", "x_m", "f_e"};
    const std::vector<std::string> names = sub.signalNames();
    columns.insert(columns.end(), names.begin() + 2, names.end());
    run.series = TimeSeries(columns);
    const long samples = long(std::floor(ground.duration() / run.Ts)) + 1;
    run.series.reserveRows(size_t(samples));
    const PhysicalPart& part = params.physical;
    double heldForce = 0;  // the force the substructure sees over this sample [N]
    std::vector<double> signals(names.size()), row(columns.size());
    Measurement y;
    for (long k = 0; k < samples; ++k) {
        const double t = double(k) * run.Ts, ag = ground.at(t);
        if (interruptSignal() != 0) {  // as the loop reads it, before the sample
            const std::string name = signalName(interruptSignal());
            run.stop = LoopStop{RunStatus::Interrupted,
                                name,
                                "",
                                k,
                                t,
                                NAN,
                                NAN,
                                "interrupted by " + name + " at t = " + std::to_string(t) + " s"};
            break;
        }
        // The specimen moves with floor 1: its force at t_k with the floor's
        // acceleration under the force applied over the coming sample.
        const SeismicFrame& frame = sub.substructure();
        y.t = t;
        y.x_table = frame.displacement()[0];
        y.F_actuator = options.forceDelay == 0
                           ? idealSpecimenForce(frame, part, ag)
                           : part.stiffness * y.x_table + part.damping() * frame.velocity()[0] +
                                 part.mass * frame.acceleration(ag, heldForce)[0];
        sub.reference(k, t, y);
        sub.signalValues(signals.data(), signals.size());
        row[0] = t, row[1] = ag, row[2] = y.x_table, row[3] = y.x_table, row[4] = sub.measuredForce();
        std::copy(signals.begin() + 2, signals.end(), row.begin() + 5);
        run.series.append(row);
        heldForce = sub.measuredForce();  // measured at t_k, used from t_k+1 (forceDelay = 1)
    }
    run.J.fill(NAN);
    if (run.series.rows() >= 2)
        run.J = benchmarkCriteria(sub.measured(), sub.substructureFloors(), sub.referenceFloors(), run.Ts);
    run.floorPeaks = floorPeaksOf(sub);
    return run;
}

namespace {

/// metrics.json's `benchmark` (J1..J9) and `seismic` (the case) objects.
JsonObject criteriaJson(const BenchmarkCriteria& J) {
    JsonObject benchmark;
    for (size_t j = 0; j < J.size(); ++j) benchmark.set("J" + std::to_string(j + 1), J[j]);
    return benchmark;
}

JsonObject caseJson(const SeismicParams& params, double rateHz, int forceDelay, const char* actuator) {
    JsonObject seismic;
    seismic.set("record", params.record)
        .set("partition", params.partition)
        .set("intensity", params.intensity)
        .set("rate_hz", rateHz)
        .set("force_delay_samples", forceDelay)
        .set("actuator", actuator)
        .set("force", params.force)
        .set("integration", params.integration);
    return seismic;
}

}  // namespace

JsonObject seismicMetricsJson(const SeismicRun& run, const SeismicParams& params,
                              const SeismicRunOptions& options) {
    JsonObject m;
    m.set("status", statusName(run.stop ? run.stop->status : RunStatus::Ok));
    if (run.stop) m.set("message", run.stop->message);
    addStopRecord(m, run.stop);
    m.set("benchmark", criteriaJson(run.J))
        .set("seismic", caseJson(params, options.rateHz, options.forceDelay, "ideal"));
    for (const auto& [name, peak] : run.floorPeaks) m.set(name, peak);
    return m;
}

RunResult idealSeismicResult(SeismicRun run, const SeismicParams& params, const SeismicRunOptions& options,
                             const Config& cfg, const RunOutput& out) {
    RunResult r;
    r.command = "seismic";
    r.metrics = seismicMetricsJson(run, params, options);
    r.run.samples = long(run.series.rows());
    r.run.stats.simulatedTime = run.series.rows() > 0 ? double(run.series.rows() - 1) * run.Ts : 0.0;
    if (run.stop) {
        r.status = r.run.stats.status = run.stop->status;
        r.message = r.run.stats.message = run.stop->message;
        r.run.stop = run.stop;
    }
    r.run.series = std::move(run.series);
    if (out.dir.empty()) return r;
    prepareOutputDir(out.dir, {"config.ini", "timeseries.csv", kMatFileName, "metrics.json"});
    writeFileAtomically(out.dir + "/config.ini", out.configHeader + cfg.toIni());
    r.series().writeCsv(out.dir + "/timeseries.csv");
    if (writesMat(cfg)) writeRunMat(out.dir + "/" + kMatFileName, r, cfg, true);
    r.metrics.write(out.dir + "/metrics.json");
    return r;
}

namespace {

/// The table controller behind the benchmark's converters (Converter:
/// quantized, saturated). pi-lead as the benchmark's diagram wires it: the
/// target through the A/D into the lead, the lead's output through the D/A,
/// the error (lead output - x_m) through the A/D into the PI, its command
/// through the D/A (docs/MODEL.md section 18). Any other law: its reference
/// and the measured displacement through the A/D, its command through the D/A.
class ConvertedController : public Controller {
public:
    ConvertedController(Controller& law, Converter converter) : m_law(law), m_q(converter) {
        if (const auto* p = dynamic_cast<const PiLeadController*>(&law)) {
            m_piLead = true;
            m_lead = p->lead();
            m_pi = p->pi();
        }
    }
    double update(double x_ref, const Measurement& y) override {
        if (m_piLead) {
            m_target = m_q(m_lead.step(m_q(x_ref)));
            return m_q(m_pi.step(m_q(m_target - y.x_table)));
        }
        m_y = y;
        m_y.x_table = m_q(y.x_table);
        return m_q(m_law.update(m_q(x_ref), m_y));
    }
    std::vector<std::pair<std::string, double>> signals() const override {
        if (m_piLead) return {{"x_lead", m_target}};
        return m_law.signals();
    }
    std::vector<std::string> signalNames() const override {
        return m_piLead ? signalNamesOf(signals()) : m_law.signalNames();
    }
    void signalValues(double* out, size_t n) const override {
        if (m_piLead)
            copySignalValues(signals(), out, n);
        else
            m_law.signalValues(out, n);
    }
    std::string checkReference(double maxFrequencyHz) const override {
        return m_law.checkReference(maxFrequencyHz);
    }

private:
    Controller& m_law;
    Converter m_q;
    Measurement m_y;  // the converted readings (no allocation after the first sample)
    bool m_piLead = false;
    DiscreteTransferFunction m_lead, m_pi;  // pi-lead's own, stepped between the converters
    double m_target = 0;                    // the lead's output through the D/A [m]
};

}  // namespace

Config seismicCaseConfig(const Config& cfg, const SeismicParams& params) {
    const PlantParams plant = PlantParams::fromConfig(cfg);
    if (plant.specimen != SpecimenKind::Spring)
        throw ConfigError("specimen", cfg.getString("specimen"),
                          "seismic.actuator = plant needs specimen = spring (the frame's physical part)");
    if (params.force == "difference" && cfg.getFlag("sensors.noise"))
        throw ConfigError(
            "seismic.force", params.force,
            "differentiates the measured displacement: needs sensors.noise = off (the benchmark "
            "differentiates the noise-free one)");
    Config c = cfg;
    c.set("chirp.duration", text(params.groundMotion().duration()));
    c.set("chirp.repeat", "1");
    c.set("chirp.table", "0");
    return c;
}

SeismicLoopRun runSeismicLoop(const Config& cfg, const RunOutput& out, const ProgressCallback& progress) {
    const Case c(CaseCommand::Seismic, cfg);  // validates every key before writing
    requireSeismicLoop(c);
    return runSeismicCase(c.loopCase(), nullptr, out, progress);
}

void requireSeismicLoop(const Case& c) {
    if (!c.hasLoop())
        throw ConfigError("seismic.actuator", c.config().getString("seismic.actuator"),
                          "the ideal actuator has no plant and no controller (expected plant)");
}

Config withCaseDefaults(CaseCommand command, Config cfg, const std::set<std::string>& given) {
    return command == CaseCommand::Seismic ? withSeismicDefaults(std::move(cfg), given) : cfg;
}

BenchmarkCriteria benchmarkOf(const JsonObject& metrics) {
    BenchmarkCriteria J;
    J.fill(NAN);
    const auto& m = metrics.json();
    if (!m.contains("benchmark")) return J;
    for (size_t j = 0; j < J.size(); ++j) {
        const auto& v = m["benchmark"]["J" + std::to_string(j + 1)];
        if (v.is_number()) J[j] = v.get<double>();
    }
    return J;
}

SeismicLoopRun runSeismicCase(const Case& c, const PlantParams* simulated, const RunOutput& out,
                              const ProgressCallback& progress,
                              const std::function<void(JsonObject&)>& more) {
    SeismicParams params = seismicParamsOf(c.config());
    if (simulated) {
        params.physical.mass = simulated->spring.mass;
        params.physical.stiffness = simulated->spring.stiffness;
        params.physical.dampingRatio = simulated->spring.dampingRatio;
    }
    SeismicLoopRun run;
    run.Ts = c.engine().samplePeriod();
    const Converter converter{params.converterStep, params.converterLimit};
    SeismicSubstructure substructure = substructureOf(params, run.Ts, 1);
    const std::unique_ptr<Controller> law = c.makeController();
    ConvertedController controller(*law, converter);
    RunHooks hooks;
    hooks.reference = &substructure;
    hooks.referenceName = "seismic:" + params.record;
    hooks.controller = &controller;
    hooks.controllerName = c.controllerName();
    hooks.addMetrics = [&](JsonObject& m) {
        // The chirp case's frequency evaluation is over chirp.f0..f1, a band
        // the record does not sweep: it means nothing here. The controller
        // is this command's own (hooks.controller), so the run API leaves
        // out controller_uses_specimen: it goes where other runs have it.
        nlohmann::ordered_json fields = nlohmann::ordered_json::object();
        for (const auto& [key, value] : m.json().items()) {
            if (key.rfind("FEI", 0) == 0) continue;
            fields[key] = value;
            if (key == "controller") fields["controller_uses_specimen"] = c.usesSpecimen();
        }
        m = JsonObject(std::move(fields));
        run.J = benchmarkCriteria(substructure.measured(), substructure.substructureFloors(),
                                  substructure.referenceFloors(), run.Ts);
        JsonObject seismic = caseJson(params, 1.0 / run.Ts, 1, "plant");
        seismic.set("converter_step", params.converterStep).set("converter_limit", params.converterLimit);
        m.set("command", "seismic").set("benchmark", criteriaJson(run.J)).set("seismic", seismic);
        for (const auto& [name, peak] : floorPeaksOf(substructure)) m.set(name, peak);
        if (more) more(m);
    };
    run.result = simulated ? c.runOn(*simulated, hooks) : c.run(out, progress, hooks);
    return run;
}

// --- the seismic case of the run API (Run.h) -----------------------------------

void Case::initSeismic(const Config& cfg) {
    const SeismicParams params = seismicParamsOf(cfg);  // every seismic.* key
    if (params.actuator != "plant") {
        // The ideal actuator: no plant and no controller, the configuration
        // as given (config.ini); runIdealSeismic checks the rate.
        m_plant = PlantParams::fromConfig(cfg);
        m_controllerName = cfg.getString("controller");
        m_engine.engine = cfg.getString("engine");
        return;
    }
    Case loop(CaseCommand::Chirp, seismicCaseConfig(cfg, params));
    *this = loop;  // its configuration, plant, engine, law and warnings
    m_command = CaseCommand::Seismic;
    m_loop = std::make_shared<const Case>(std::move(loop));
}

RunResult Case::runSeismic(const PlantParams* simulated, const RunOutput& out,
                           const ProgressCallback& progress, const RunHooks& hooks) const {
    if (hooks.controller || hooks.reference || hooks.substructure)
        throw ConfigError(hooks.controller ? "controller" : "reference",
                          hooks.controller ? hooks.controllerName : hooks.referenceName,
                          "the seismic case runs its configured controller on the frame's substructure");
    if (!m_loop) {
        if (simulated) requireSeismicLoop(*this);
        const SeismicParams params = seismicParamsOf(*m_cfg);
        SeismicRunOptions options;
        options.rateHz = m_cfg->getReal("control.rate_hz");
        return idealSeismicResult(runIdealSeismic(params, options), params, options, *m_cfg, out);
    }
    RunResult r = runSeismicCase(*m_loop, simulated, out, progress, hooks.addMetrics).result;
    r.command = commandName(CaseCommand::Seismic);  // metrics.json says so too
    return r;
}

const Case& Case::loopCase() const { return m_loop ? *m_loop : *this; }

}  // namespace vrths
