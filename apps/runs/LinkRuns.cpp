#include "LinkRuns.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "apps/link/Pacer.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/LinearModel.h"
#include "controllers/loop/Interrupt.h"
#include "controllers/loop/SampledLoop.h"
#include "models/Metrics.h"
#include "models/Specimen.h"

namespace vrths {

namespace {

/// What stands on a case's tables, as the link names it: the specimen,
/// its tables (the car's T, else 1), the quarter's sprung masses.
LinkTables linkTablesOf(const Case& c) {
    LinkTables t;
    t.specimen = nameOf(kSpecimenNames, c.plant().specimen);
    t.tables = size_t(c.plant().numTables());
    if (!c.plant().isCar()) t.massNames = c.plant().vehicle.massNames();
    return t;
}

/// The case's bridge substructure: one reference channel per table.
std::unique_ptr<ReferenceSource> bridgeSubstructureOf(const Case& c) {
    const StandardVbiSetup& setup = c.vbiSetup();
    const double Ts = c.engine().samplePeriod();
    return std::make_unique<VbiSubstructure>(setup.bridge, setup.vbi, c.plant(), setup.irregularity, Ts);
}

/// The session the substructure side asks for: the case's specimen and
/// tables, rate, samples, every measurement channel, and the tables'
/// references followed by the substructure's signals as targets.
LinkSession wantedSession(const Case& c, const ReferenceSource& substructure) {
    const LinkTables tables = linkTablesOf(c);
    LinkSession wanted;
    wanted.specimen = tables.specimen;
    wanted.tables = tables.tables;
    wanted.mode = LinkParams::fromConfig(c.config()).mode;
    wanted.rateHz = c.engine().rateHz;
    wanted.samples = c.lastSample() + 1;
    wanted.measurements = measurementChannelsOf(tables);
    wanted.targets = LinkSession::referenceChannels(tables);
    for (const auto& s : substructure.signalNames()) wanted.targets.push_back(s);
    return wanted;
}

/// The substructure side's rows: t, the measurements as received (t_k
/// once), the targets, and in realtime whether the sample was computed on
/// the last measurements; kept in memory and streamed to timeseries.csv.part.
class SubstructureRecord {
public:
    SubstructureRecord(const Case& c, const LinkSession& session, const RunOutput& out)
        : m_recorded(recordedOf(session.measurements), linkTablesOf(c)),
          m_realtime(session.mode == LinkMode::Realtime),
          m_series(columnsOf(session)) {
        m_series.reserveRows(size_t(c.lastSample() + 1));
        m_row.assign(m_series.columns().size(), 0.0);
        if (out.dir.empty()) return;
        prepareOutputDir(out.dir, runOutputNames());
        writeFileAtomically(out.dir + "/config.ini", out.configHeader + c.config().toIni());
        if (!out.timeseries) return;
        m_csv = std::make_unique<CsvStream>(out.dir + "/timeseries.csv");
        m_csv->header(m_series.columns());
    }

    void add(double t, const Measurement* y, const std::vector<double>& target, bool held) {
        double* v = m_row.data();
        *v++ = t;
        m_recorded.encode(y, v);
        v += m_recorded.size();
        for (double x : target) *v++ = x;
        if (m_realtime) *v++ = held ? 1.0 : 0.0;
        m_series.append(m_row.data());
        if (m_csv) m_csv->row(m_row.data(), m_row.size());
    }
    /// A write error ends the run here, nothing committed.
    void flush() {
        if (m_csv) m_csv->flush();
    }
    /// metrics.json, then timeseries.csv (as a table's run, Run.cpp: never a
    /// complete-looking series alone).
    void commit(const JsonObject& metrics, const std::string& dir) {
        if (dir.empty()) return;
        metrics.write(dir + "/metrics.json");
        try {
            if (m_csv) m_csv->commit();
        } catch (...) {
            std::error_code ec;
            std::filesystem::remove(dir + "/metrics.json", ec);
            throw;
        }
    }
    TimeSeries& series() { return m_series; }

private:
    static std::vector<std::string> recordedOf(const std::vector<std::string>& measurements) {
        std::vector<std::string> recorded;
        for (const auto& name : measurements)
            if (name != "t") recorded.push_back(name);
        return recorded;
    }
    static std::vector<std::string> columnsOf(const LinkSession& session) {
        std::vector<std::string> columns{"t"};
        for (const auto& name : recordedOf(session.measurements)) columns.push_back(name);
        columns.insert(columns.end(), session.targets.begin(), session.targets.end());
        if (session.mode == LinkMode::Realtime) columns.push_back("measurement_held");
        return columns;
    }

    MeasurementChannels m_recorded;
    bool m_realtime;
    TimeSeries m_series;
    std::vector<double> m_row;
    std::unique_ptr<CsvStream> m_csv;
};

/// How the substructure's loop ended: its stop (none: every sample
/// answered) and, after the watchdog, the table's silence then [s].
struct SubstructureEnd {
    std::optional<LoopStop> stop;
    double silentAtStop = -1;
};

/// The substructure's loop stopped at sample k.
LoopStop stopAt(long k, double Ts, const std::string& reason, const std::string& message,
                RunStatus status = RunStatus::Interlock) {
    return LoopStop{status, reason, "", k, double(k) * Ts, NAN, NAN, message};
}

/// The loop's stop for what the link's next() brought instead of a
/// measurement of sample k (none for a measurement).
std::optional<LoopStop> stopOf(const SubstructureLink::Next& next, long k, double Ts, double timeout) {
    using Kind = SubstructureLink::Next::Kind;
    if (next.kind == Kind::Timeout)
        return stopAt(k, Ts, "link.timeout",
                      "link.timeout: no message from the table for " + formatExact(timeout) +
                          " s at sample " + std::to_string(k));
    if (next.kind == Kind::BadMeasurement) {
        // A number the bridge must not be driven by: the rows so far are kept.
        LoopStop s = stopAt(k, Ts, "link.bad_measurement", "link.bad_measurement: " + next.bad->text);
        s.quantity = next.bad->channel;
        s.value = next.bad->value;
        s.threshold = next.bad->bound;
        return s;
    }
    if (next.kind == Kind::Bye) {
        const auto said = next.bye.find("message");
        const std::string text = said == next.bye.end() ? "" : said->second;
        return stopAt(k, Ts, "link.peer_stopped",
                      "link.peer_stopped: the table ended the run before sample " + std::to_string(k) +
                          (text.empty() ? "" : " (" + text + ")"));
    }
    return std::nullopt;
}

/// One bridge step per measurement received, each answered with its
/// target, until the last sample or a stop.
SubstructureEnd driveSubstructure(const Case& c, ReferenceSource& substructure, SubstructureLink& link,
                                  SubstructureRecord& record, const ProgressCallback& progress) {
    const double Ts = c.engine().samplePeriod();
    const LinkTables tables = linkTablesOf(c);
    const size_t T = tables.tables;
    const MeasurementChannels channels(link.session().measurements, tables);
    std::vector<Measurement> y(T);
    for (Measurement& m : y) m.a_masses.assign(tables.massNames.size(), 0.0);
    std::vector<double> target(link.session().targets.size());
    // One bridge step at sample k on the measurements y; the row recorded.
    const auto step = [&](long k, bool held) {
        const double t = held ? double(k) * Ts : y[0].t;
        substructure.references(k, t, y.data(), target.data());
        substructure.signalValues(target.data() + T, target.size() - T);
        record.add(t, y.data(), target, held);
    };
    SubstructureEnd end;
    const long last = c.lastSample();
    for (long k = 0; k <= last && !end.stop; ++k) {
        SubstructureLink::Next next = link.next(k);
        end.stop = stopOf(next, k, Ts, LinkParams::fromConfig(c.config()).timeout);
        if (end.stop) {
            if (next.kind == SubstructureLink::Next::Kind::Timeout) end.silentAtStop = next.silentFor;
            break;
        }
        try {
            // realtime: the table moved on; the samples it did not wait for
            // are computed on the last measurements (lost).
            for (; k < next.sample && k <= last; ++k) {
                ++link.counts().lost;
                step(k, true);
            }
            for (Measurement& m : y) m.t = double(k) * Ts;
            channels.decode(next.values.data(), y.data());
            step(k, false);
        } catch (const std::exception& e) {
            end.stop = stopAt(k, Ts, "reference.error", std::string("reference.error: ") + e.what());
            break;
        }
        link.sendTarget(k, target);
        if (progress) progress("vbi substructure", k, double(k) * Ts, c.duration());
        if (interruptSignal() != 0) {
            const std::string name = signalName(interruptSignal());
            end.stop = stopAt(k, Ts, name, "interrupted by " + name, RunStatus::Interrupted);
        }
    }
    return end;
}

/// The substructure side's metrics.json: the run's status and stop, the
/// case's vbi fields, the bridge's peaks (the largest of the axles' F_I
/// with several), the link's object.
JsonObject substructureMetrics(const Case& c, const RunResult& r, const TimeSeries& series,
                               const SubstructureLink& link, double silentAtStop) {
    JsonObject m;
    m.set("command", "vbi").set("side", "substructure").set("status", statusName(r.status));
    if (!r.message.empty()) m.set("message", r.message);
    addStopRecord(m, r.run.stop);
    m.set("sample_rate_hz", c.engine().rateHz).set("samples", r.run.samples);
    m.set("simulated_time_s", r.run.stats.simulatedTime);
    addVbiCaseFields(m, c);
    if (series.rows() >= 2) {
        std::vector<double> maxMid;
        for (const auto& name : midspanColumns(int(c.vbiSetup().bridge.spans.size())))
            maxMid.push_back(maxAbs(series.get(name)));
        m.set("max_midspan_deflection_m", maxMid);
        double maxF = 0;
        for (const auto& name : series.columns())
            if (name == "F_I" || name.rfind("F_I_", 0) == 0) maxF = std::max(maxF, maxAbs(series.get(name)));
        m.set("max_F_I_N", maxF);
    }
    JsonObject linkMetrics = link.metrics();
    if (silentAtStop >= 0) {
        JsonObject w;
        w.set("reason", "link.timeout").set("peer_silent_s", silentAtStop);
        linkMetrics.set("watchdog", w);
    }
    m.set("link", linkMetrics);
    m.set("wall_time_s", r.run.stats.wallSeconds);
    return m;
}

}  // namespace

void checkSubstructureCase(const Case& c) {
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
    TableLink::Offer offer;
    offer.rateHz = c.engine().rateHz;
    offer.samples = c.lastSample() + 1;
    offer.tables = linkTablesOf(c);
    std::vector<std::string> signals;
    if (c.vbiModel() != VbiModel::Rths)
        throw ConfigError("controller", c.controllerName(),
                          "the table side of a link runs a table controller (not a standard model)");
    if (c.plant().isCar()) {
        // The car's own columns (SampledLoop.cpp's, numbered per table).
        const LoopColumns columns = specimenColumns(describeSpecimen(c.plant()));
        offer.reservedNames =
            loopOwnColumns(columns, offer.tables.tables, columns.accelerations.size(), false, FaultParams());
        signals = c.makeTablesController()->signalNames();
    } else {
        // The table's own columns (SampledLoop.cpp, Pacer.h): a target channel may not take one's name.
        offer.reservedNames = {"t",       "x_ref",  "x_table",    "v_table",         "a_table",
                               "p_load",  "u_cmd",  "F_actuator", "valve_saturated", "u_controller",
                               "dropped", "overrun"};
        for (const auto& m : offer.tables.massNames)
            for (const char* prefix : {"x_", "a_"}) offer.reservedNames.push_back(prefix + m);
        signals = c.makeController()->signalNames();
    }
    for (const auto& name : measurementChannelsOf(offer.tables)) offer.reservedNames.push_back(name);
    for (const auto& name : signals) offer.reservedNames.push_back(name);
    for (const char* name : kPacerColumns) offer.reservedNames.push_back(name);
    return offer;
}

std::unique_ptr<ReferenceSource> tablePreviewOf(const Case& c) { return bridgeSubstructureOf(c); }

RunResult runTableSide(const Case& c, TableLink& link, const RunOutput& out,
                       const ProgressCallback& progress) {
    // The known part of the references (the track ahead): a preview controller runs as in process.
    std::unique_ptr<ReferenceSource> preview;
    if (!link.preview()) {
        preview = tablePreviewOf(c);
        link.setPreview(preview.get());
    }
    RunHooks hooks;
    hooks.substructure = &link;
    hooks.addMetrics = [&link](JsonObject& m) { m.set("link", link.metrics()); };
    RunResult r = c.run(out, progress, hooks);
    link.finish(r.status, r.message);
    if (preview) link.setPreview(nullptr);
    return r;
}

RunResult runSubstructureSide(const Case& c, SubstructureLink& link, const RunOutput& out,
                              const ProgressCallback& progress) {
    checkSubstructureCase(c);
    const auto start = std::chrono::steady_clock::now();
    const double Ts = c.engine().samplePeriod();
    std::unique_ptr<ReferenceSource> substructure = bridgeSubstructureOf(c);
    link.connect(wantedSession(c, *substructure));  // before anything is written
    SubstructureRecord record(c, link.session(), out);
    const SubstructureEnd end = driveSubstructure(c, *substructure, link, record, progress);
    if (end.stop)
        link.bye(statusName(end.stop->status), end.stop->message);
    else
        link.awaitBye();  // answers a resend of the last measurement; ends on BYE or link.timeout
    record.flush();

    RunResult r;
    r.command = "vbi";
    r.status = end.stop ? end.stop->status : RunStatus::Ok;
    r.message = end.stop ? end.stop->message : "";
    const TimeSeries& series = record.series();
    r.run.samples = long(series.rows());
    r.run.stop = end.stop;
    r.run.stats.engine = "none";
    r.run.stats.status = r.status;
    r.run.stats.message = r.message;
    r.run.stats.simulatedTime = series.rows() ? double(series.rows() - 1) * Ts : 0.0;
    r.run.stats.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    JsonObject m = substructureMetrics(c, r, series, link, end.silentAtStop);
    record.commit(m, out.dir);
    r.metrics = std::move(m);
    r.run.series = std::move(record.series());
    return r;
}

OpenFrescoServer::Specimen openFrescoSpecimenOf(const Case& c) {
    OpenFrescoServer::Specimen s;
    const PlantParams& plant = c.plant();
    s.platenMass = plant.table.platenMass;
    // Each table's identified Eq. 5 model: k_h = -a32 m_t (the one table's as ever).
    const auto stiffness = [&](const TableParams& table) {
        const LinearModelParams model = LinearModelParams::fromConfig(c.config(), table);
        return -model.a32 * model.platenMass;
    };
    s.tangentStiffness = stiffness(plant.table);
    if (plant.isCar())
        for (int j = 0; j < plant.numTables(); ++j) {
            s.platenMasses.push_back(plant.tableParams(j).platenMass);
            s.stiffnesses.push_back(stiffness(plant.tableParams(j)));
        }
    return s;
}

RunResult runOpenFrescoServer(const Case& c, OpenFrescoServer& server, const RunOutput& out,
                              const ProgressCallback& progress) {
    RunHooks hooks;
    hooks.reference = &server;
    hooks.referenceName = "openfresco";
    hooks.addMetrics = [&server](JsonObject& m) { m.set("openfresco", server.metrics()); };
    return c.run(out, progress, hooks);
}

}  // namespace vrths
