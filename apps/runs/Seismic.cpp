#include "Seismic.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "bridge/SeismicFrame.h"
#include "controllers/Controller.h"
#include "models/Parameters.h"

namespace vrths {

SeismicParams seismicParamsOf(const Config& cfg) {
    SeismicParams params = SeismicParams::fromConfig(cfg);
    const SpringParams spring = PlantParams::fromConfig(cfg).spring;
    params.physical.mass = spring.mass;
    params.physical.stiffness = spring.stiffness;
    params.physical.dampingRatio = spring.dampingRatio;
    return params;
}

SeismicRun runIdealSeismic(const SeismicParams& params, const SeismicRunOptions& options) {
    if (!(options.rateHz > 0) || !std::isfinite(options.rateHz))
        throw ConfigError("control.rate_hz", std::to_string(options.rateHz), "must be positive");
    if (options.forceDelay != 0 && options.forceDelay != 1)
        throw ConfigError("force delay", std::to_string(options.forceDelay), "expected 0 or 1 samples");
    const GroundMotion ground = params.groundMotion();
    const FramePartition partition = params.frame();
    SeismicRun run;
    run.Ts = 1.0 / options.rateHz;
    SeismicFrame sub = SeismicFrame::numerical(partition, run.Ts),
                 ref = SeismicFrame::reference(partition, run.Ts);
    const Eigen::Index n = sub.floors();
    if (n < 3)
        throw ConfigError("seismic.frame_file", params.frameFile, "the criteria need three floors or more");
    std::vector<std::string> columns = {"t", "a_g", "x_target", "x_m", "f_e"};
    for (const char* frame : {"x_n_", "x_ref_"})
        for (Eigen::Index i = 1; i <= n; ++i) columns.push_back(frame + std::to_string(i));
    run.series = TimeSeries(columns);
    const long samples = long(std::floor(ground.duration() / run.Ts)) + 1;
    run.series.reserveRows(size_t(samples));
    std::array<std::vector<double>, 3> xn, xr;
    std::vector<double> xm;
    const PhysicalPart& part = params.physical;
    double heldForce = 0;  // the force the substructure sees over this sample [N]
    std::vector<double> row(columns.size());
    for (long k = 0; k < samples; ++k) {
        const double t = double(k) * run.Ts, ag = ground.at(t);
        // The specimen moves with floor 1: its force at t_k with the floor's
        // acceleration under the force applied over the coming sample.
        double force;
        if (options.forceDelay == 0) {
            force = idealSpecimenForce(sub, part, ag);
            heldForce = force;
        } else {
            force = part.stiffness * sub.displacement()[0] + part.damping() * sub.velocity()[0] +
                    part.mass * sub.acceleration(ag, heldForce)[0];
        }
        const Eigen::VectorXd x = sub.displacement(), y = ref.displacement();
        row[0] = t, row[1] = ag, row[2] = x[0], row[3] = x[0], row[4] = force;
        for (Eigen::Index i = 0; i < n; ++i) {
            row[size_t(5 + i)] = x[i];
            row[size_t(5 + n + i)] = y[i];
            if (i < 3) {
                xn[size_t(i)].push_back(x[i]);
                xr[size_t(i)].push_back(y[i]);
            }
        }
        xm.push_back(x[0]);
        run.series.append(row);
        sub.step(ag, heldForce);
        ref.step(ag, 0);
        heldForce = force;  // measured at t_k, used from t_k+1 (forceDelay = 1)
    }
    run.J = benchmarkCriteria(xm, xn, xr, run.Ts);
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
        .set("actuator", actuator);
    return seismic;
}

}  // namespace

JsonObject seismicMetricsJson(const SeismicRun& run, const SeismicParams& params,
                              const SeismicRunOptions& options) {
    JsonObject m;
    m.set("status", "ok")
        .set("benchmark", criteriaJson(run.J))
        .set("seismic", caseJson(params, options.rateHz, options.forceDelay, "ideal"));
    for (const std::string& c : run.series.columns()) {
        if (c.rfind("x_n_", 0) != 0 && c.rfind("x_ref_", 0) != 0) continue;
        double peak = 0;
        for (double v : run.series.get(c)) peak = std::max(peak, std::abs(v));
        m.set("peak_" + c, peak);
    }
    return m;
}

namespace {

/// The table controller behind the benchmark's converters: its reference
/// and the measured displacement through the A/D, its command through the
/// D/A (Converter: quantized, saturated). Its signals are the law's.
class ConvertedController : public Controller {
public:
    ConvertedController(Controller& law, Converter converter) : m_law(law), m_q(converter) {}
    double update(double x_ref, const Measurement& y) override {
        m_y = y;
        m_y.x_table = m_q(y.x_table);
        return m_q(m_law.update(m_q(x_ref), m_y));
    }
    std::vector<std::pair<std::string, double>> signals() const override { return m_law.signals(); }
    std::vector<std::string> signalNames() const override { return m_law.signalNames(); }
    void signalValues(double* out, size_t n) const override { m_law.signalValues(out, n); }
    std::string checkReference(double maxFrequencyHz) const override {
        return m_law.checkReference(maxFrequencyHz);
    }

private:
    Controller& m_law;
    Converter m_q;
    Measurement m_y;  // the converted readings (no allocation after the first sample)
};

std::string exactText(double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
}

}  // namespace

Config seismicCaseConfig(const Config& cfg, const SeismicParams& params) {
    const PlantParams plant = PlantParams::fromConfig(cfg);
    if (plant.specimen != SpecimenKind::Spring)
        throw ConfigError("specimen", cfg.getString("specimen"),
                          "seismic.actuator = plant needs specimen = spring (the frame's physical part)");
    Config c = cfg;
    c.set("chirp.duration", exactText(params.groundMotion().duration()));
    c.set("chirp.repeat", "1");
    c.set("chirp.table", "0");
    return c;
}

Case seismicCase(const Config& cfg) {
    const SeismicParams params = seismicParamsOf(cfg);
    if (params.actuator != "plant")
        throw ConfigError("seismic.actuator", params.actuator,
                          "the ideal actuator has no plant and no controller (expected plant)");
    return Case::chirp(seismicCaseConfig(cfg, params));
}

SeismicLoopRun runSeismicLoop(const Config& cfg, const RunOutput& out, const ProgressCallback& progress) {
    return runSeismicCase(seismicCase(cfg), nullptr, out, progress);  // validates every key before writing
}

SeismicLoopRun runSeismicCase(const Case& c, const PlantParams* simulated, const RunOutput& out,
                              const ProgressCallback& progress) {
    SeismicParams params = seismicParamsOf(c.config());
    if (simulated) {
        params.physical.mass = simulated->spring.mass;
        params.physical.stiffness = simulated->spring.stiffness;
        params.physical.dampingRatio = simulated->spring.dampingRatio;
    }
    SeismicLoopRun run;
    run.Ts = c.engine().samplePeriod();
    const Converter converter{params.converterStep, params.converterLimit};
    SeismicSubstructure substructure(params.frame(), params.groundMotion(), run.Ts, 1, converter);
    const std::unique_ptr<Controller> law = c.makeController();
    ConvertedController controller(*law, converter);
    RunHooks hooks;
    hooks.reference = &substructure;
    hooks.referenceName = "seismic:" + params.record;
    hooks.controller = &controller;
    hooks.controllerName = c.controllerName();
    hooks.addMetrics = [&](JsonObject& m) {
        run.J = benchmarkCriteria(substructure.measured(), substructure.substructureFloors(),
                                  substructure.referenceFloors(), run.Ts);
        JsonObject seismic = caseJson(params, 1.0 / run.Ts, 1, "plant");
        seismic.set("converter_step", params.converterStep).set("converter_limit", params.converterLimit);
        // The law behind the converters is the case's: whether it read the specimen's keys.
        m.set("command", "seismic").set("controller_uses_specimen", c.usesSpecimen());
        m.set("benchmark", criteriaJson(run.J)).set("seismic", seismic);
        for (size_t i = 0; i < 3; ++i) {
            double pn = 0, pr = 0;
            for (double v : substructure.substructureFloors()[i]) pn = std::max(pn, std::abs(v));
            for (double v : substructure.referenceFloors()[i]) pr = std::max(pr, std::abs(v));
            m.set("peak_x_n_" + std::to_string(i + 1), pn).set("peak_x_ref_" + std::to_string(i + 1), pr);
        }
    };
    run.result = simulated ? c.runOn(*simulated, hooks) : c.run(out, progress, hooks);
    return run;
}

}  // namespace vrths
