#include "LinkRuns.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "apps/link/Pacer.h"
#include "bridge/ModalBridge.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/LinearModel.h"
#include "controllers/loop/Interrupt.h"
#include "models/Metrics.h"

namespace vrths {

namespace {

/// The link and the OpenFresco server carry one table: the car's tables
/// (specimen = car) are refused before a socket is opened.
void refuseCar(const Case& c, const std::string& what) {
    if (c.plant().isCar())
        throw ConfigError("specimen", "car",
                          what + " the quarter vehicle's one table, not the car's " +
                              std::to_string(c.plant().numTables()) + " (specimen = quarter)");
}

}  // namespace

void checkSubstructureCase(const Case& c) {
    refuseCar(c, "the link carries");
    if (c.command() != CaseCommand::Vbi || c.vbiModel() != VbiModel::Rths || c.comparesStandard())
        throw ConfigError("controller", c.controllerName(),
                          "--link runs a vbi case's bridge substructure against a table (no standard model, "
                          "no --compare-standard)");
    if (c.realtime().enabled)
        throw ConfigError("realtime", "on",
                          "the substructure side is paced by the table's messages: set realtime (or "
                          "link.mode = realtime) on the table's side");
}

TableLink::Offer tableOfferOf(const Case& c) {
    refuseCar(c, "the link carries");
    std::unique_ptr<Controller> controller = c.makeController();
    if (!controller)
        throw ConfigError("controller", c.controllerName(),
                          "the table side of a link runs a table controller (not a standard model)");
    TableLink::Offer offer;
    offer.rateHz = c.engine().rateHz;
    offer.samples = c.lastSample() + 1;
    offer.massNames = c.plant().vehicle.massNames();
    // The table's own columns (SampledLoop.cpp, Pacer.h): a target channel may not take one's name.
    offer.reservedNames = {"t",     "x_ref",      "x_table",         "v_table",      "a_table", "p_load",
                           "u_cmd", "F_actuator", "valve_saturated", "u_controller", "dropped", "overrun"};
    for (const auto& m : offer.massNames)
        for (const char* prefix : {"x_", "a_"}) offer.reservedNames.push_back(prefix + m);
    for (const auto& name : measurementChannels(offer.massNames)) offer.reservedNames.push_back(name);
    for (const auto& name : controller->signalNames()) offer.reservedNames.push_back(name);
    for (const char* name : kPacerColumns) offer.reservedNames.push_back(name);
    return offer;
}

RunResult runTableSide(const Case& c, TableLink& link, const RunOutput& out,
                       const ProgressCallback& progress) {
    refuseCar(c, "the link carries");
    RunHooks hooks;
    hooks.substructure = &link;
    hooks.addMetrics = [&link](JsonObject& m) { m.set("link", link.metrics()); };
    RunResult r = c.run(out, progress, hooks);
    link.finish(r.status, r.message);
    return r;
}

RunResult runSubstructureSide(const Case& c, SubstructureLink& link, const RunOutput& out,
                              const ProgressCallback& progress) {
    checkSubstructureCase(c);
    const auto start = std::chrono::steady_clock::now();
    const double Ts = c.engine().samplePeriod();
    const StandardVbiSetup& setup = c.vbiSetup();
    const std::vector<std::string> masses = c.plant().vehicle.massNames();
    VbiSubstructure substructure(setup.bridge, setup.vbi, c.plant(), setup.irregularity, Ts);

    LinkSession wanted;
    wanted.mode = LinkParams::fromConfig(c.config()).mode;
    wanted.rateHz = c.engine().rateHz;
    wanted.samples = c.lastSample() + 1;
    wanted.measurements = measurementChannels(masses);
    wanted.targets = {"x_ref"};
    for (const auto& s : substructure.signalNames()) wanted.targets.push_back(s);
    link.connect(wanted);  // before anything is written
    const MeasurementChannels channels(link.session().measurements, masses);

    const bool writing = !out.dir.empty();
    std::unique_ptr<CsvStream> csv;
    if (writing) {
        prepareOutputDir(out.dir, runOutputNames());
        writeFileAtomically(out.dir + "/config.ini", out.configHeader + c.config().toIni());
        if (out.timeseries) csv = std::make_unique<CsvStream>(out.dir + "/timeseries.csv");
    }
    const bool realtime = wanted.mode == LinkMode::Realtime;
    // t, the measurements as received (t_k once), the target, and in realtime
    // whether the sample was computed on the last measurements.
    std::vector<std::string> recorded;
    for (const auto& name : link.session().measurements)
        if (name != "t") recorded.push_back(name);
    const MeasurementChannels recordedChannels(recorded, masses);
    std::vector<std::string> columns{"t"};
    columns.insert(columns.end(), recorded.begin(), recorded.end());
    columns.insert(columns.end(), wanted.targets.begin(), wanted.targets.end());
    if (realtime) columns.push_back("measurement_held");
    TimeSeries series(columns);
    series.reserveRows(size_t(c.lastSample() + 1));
    if (csv) csv->header(columns);

    Measurement y;
    y.a_masses.assign(masses.size(), 0.0);
    std::vector<double> target(wanted.targets.size()), row(columns.size());
    std::optional<LoopStop> stop;
    const auto stopWith = [&](RunStatus status, const std::string& reason, long k,
                              const std::string& message) {
        stop = LoopStop{status, reason, "", k, double(k) * Ts, NAN, NAN, message};
    };
    // One bridge step at sample k on the measurements y; the row recorded.
    const auto step = [&](long k, bool held) {
        const double t = held ? double(k) * Ts : y.t;
        target[0] = substructure.reference(k, t, y);
        substructure.signalValues(target.data() + 1, target.size() - 1);
        double* v = row.data();
        *v++ = t;
        recordedChannels.encode(y, v);
        v += recordedChannels.size();
        for (double x : target) *v++ = x;
        if (realtime) *v++ = held ? 1.0 : 0.0;
        series.append(row.data());
        if (csv) csv->row(row.data(), row.size());
    };
    long k = 0;
    const long last = c.lastSample();
    double silentAtStop = -1;  // the watchdog's: since the table's last good message [s]
    for (; k <= last && !stop; ++k) {
        SubstructureLink::Next next = link.next(k);
        if (next.kind == SubstructureLink::Next::Kind::Timeout) {
            silentAtStop = next.silentFor;
            stopWith(RunStatus::Interlock, "link.timeout", k,
                     "link.timeout: no message from the table for " +
                         formatExact(LinkParams::fromConfig(c.config()).timeout) + " s at sample " +
                         std::to_string(k));
            break;
        }
        if (next.kind == SubstructureLink::Next::Kind::BadMeasurement) {
            // A number the bridge must not be driven by: the rows so far are kept.
            LoopStop s;
            s.reason = "link.bad_measurement";
            s.quantity = next.bad->channel;
            s.sample = k;
            s.time = double(k) * Ts;
            s.value = next.bad->value;
            s.threshold = next.bad->bound;
            s.message = "link.bad_measurement: " + next.bad->text;
            stop = s;
            break;
        }
        if (next.kind == SubstructureLink::Next::Kind::Bye) {
            const std::string said = next.bye.count("message") ? next.bye["message"] : "";
            stopWith(RunStatus::Interlock, "link.peer_stopped", k,
                     "link.peer_stopped: the table ended the run before sample " + std::to_string(k) +
                         (said.empty() ? "" : " (" + said + ")"));
            break;
        }
        try {
            // realtime: the table moved on; the samples it did not wait for
            // are computed on the last measurements (lost).
            for (; k < next.sample && k <= last; ++k) {
                ++link.counts().lost;
                step(k, true);
            }
            y.t = double(k) * Ts;
            channels.decode(next.values.data(), y);
            step(k, false);
        } catch (const std::exception& e) {
            stopWith(RunStatus::Interlock, "reference.error", k, std::string("reference.error: ") + e.what());
            break;
        }
        link.sendTarget(k, target);
        if (progress) progress("vbi substructure", k, double(k) * Ts, c.duration());
        if (interruptSignal() != 0) {
            const std::string name = signalName(interruptSignal());
            stopWith(RunStatus::Interrupted, name, k, "interrupted by " + name);
        }
    }
    if (stop)
        link.bye(statusName(stop->status), stop->message);
    else
        link.awaitBye();    // answers a resend of the last measurement; ends on BYE or link.timeout
    if (csv) csv->flush();  // a write error ends the run here, nothing committed

    RunResult r;
    r.command = "vbi";
    r.status = stop ? stop->status : RunStatus::Ok;
    r.message = stop ? stop->message : "";
    r.run.samples = long(series.rows());
    r.run.stop = stop;
    r.run.stats.engine = "none";
    r.run.stats.status = r.status;
    r.run.stats.message = r.message;
    r.run.stats.simulatedTime = series.rows() ? double(series.rows() - 1) * Ts : 0.0;
    r.run.stats.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    JsonObject m;
    m.set("command", "vbi").set("side", "substructure").set("status", statusName(r.status));
    if (!r.message.empty()) m.set("message", r.message);
    addStopRecord(m, stop);
    m.set("sample_rate_hz", c.engine().rateHz).set("samples", r.run.samples);
    m.set("simulated_time_s", r.run.stats.simulatedTime);
    addVbiCaseFields(m, c);
    if (series.rows() >= 2) {
        std::vector<double> maxMid;
        for (const auto& name : midspanColumns(substructure.bridge().numSpans()))
            maxMid.push_back(maxAbs(series.get(name)));
        m.set("max_midspan_deflection_m", maxMid);
        m.set("max_F_I_N", maxAbs(series.get("F_I")));
    }
    JsonObject linkMetrics = link.metrics();
    if (silentAtStop >= 0) {
        JsonObject w;
        w.set("reason", "link.timeout").set("peer_silent_s", silentAtStop);
        linkMetrics.set("watchdog", w);
    }
    m.set("link", linkMetrics);
    m.set("wall_time_s", r.run.stats.wallSeconds);
    if (writing) {
        // timeseries.csv last, as a table's run (Run.cpp): never a complete-looking series alone.
        m.write(out.dir + "/metrics.json");
        try {
            if (csv) csv->commit();
        } catch (...) {
            std::error_code ec;
            std::filesystem::remove(out.dir + "/metrics.json", ec);
            throw;
        }
    }
    r.metrics = std::move(m);
    r.run.series = std::move(series);
    return r;
}

OpenFrescoServer::Specimen openFrescoSpecimenOf(const Case& c) {
    refuseCar(c, "the OpenFresco server serves");
    OpenFrescoServer::Specimen s;
    if (c.plant().specimen == SpecimenKind::Quarter) {
        s.wheelMass = c.plant().vehicle.wheelMass;
        s.masses = c.plant().vehicle.masses;
    }
    const LinearModelParams model = LinearModelParams::fromConfig(c.config(), c.plant().table);
    s.tangentStiffness = -model.a32 * model.platenMass;
    return s;
}

RunResult runOpenFrescoServer(const Case& c, OpenFrescoServer& server, const RunOutput& out,
                              const ProgressCallback& progress) {
    refuseCar(c, "the OpenFresco server serves");
    RunHooks hooks;
    hooks.reference = &server;
    hooks.referenceName = "openfresco";
    hooks.addMetrics = [&server](JsonObject& m) { m.set("openfresco", server.metrics()); };
    return c.run(out, progress, hooks);
}

}  // namespace vrths
