#include "Run.h"

#include <fcntl.h>
#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <stdexcept>

#include "MatFile.h"
#include "TableMetrics.h"
#include "apps/engines/SampledStandard.h"
#include "apps/engines/SimbodyBuild.h"
#include "apps/link/Pacer.h"
#include "bridge/ModalBridge.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/DesignReport.h"
#include "controllers/LoopAnalysis.h"
#include "controllers/NoneController.h"
#include "controllers/loop/Interrupt.h"
#include "models/Files.h"
#include "models/FrequencyMetrics.h"
#include "models/Metrics.h"
#include "models/Specimen.h"
#include "models/StepMetrics.h"
#include "models/TableScale.h"

namespace fs = std::filesystem;

namespace vrths {

const char* const kStandardController = "standard";
const char* const kStandardSampledController = "standard-sampled";

const std::vector<StandardModelInfo>& standardModels() {
    static const std::vector<StandardModelInfo> models{
        {kStandardController,
         "(vbi only) the standard RTHS model: table transfer function 1, wheel set on the track"},
        {kStandardSampledController,
         "(vbi only, reference engine) ideal table with the sampled RTHS coupling of the bridge"}};
    return models;
}

const char* commandName(CaseCommand command) {
    switch (command) {
        case CaseCommand::Chirp:
            return "chirp";
        case CaseCommand::Vbi:
            return "vbi";
        case CaseCommand::Seismic:
            return "seismic";
    }
    return "chirp";
}

CaseCommand caseCommandOf(const std::string& name, const std::string& key, const std::string& where) {
    for (const CaseCommand c : {CaseCommand::Chirp, CaseCommand::Vbi, CaseCommand::Seismic})
        if (name == commandName(c)) return c;
    throw ConfigError(key, name, "expected chirp, vbi or seismic" + where);
}

VbiModel vbiModelOf(const std::string& controllerName) {
    if (controllerName == kStandardController) return VbiModel::Standard;
    if (controllerName == kStandardSampledController) return VbiModel::StandardSampled;
    return VbiModel::Rths;
}

namespace {

// The designed loop of the named controller, on the Eq. 5 model it knows
// (model.*), for the loop analysis; null when the controller has no
// single-table law (a coupled law of several tables only).
std::optional<std::pair<ControllerMaker, SampledTablePlant>> designedLoopOf(const std::string& name,
                                                                            const ControllerContext& ctx) {
    const ControllerInfo* info = ControllerRegistry::instance().find(name);
    if (!info || !info->factory) return std::nullopt;
    ControllerMaker make = [name, ctx] { return ControllerRegistry::instance().create(name, ctx); };
    return std::make_pair(
        make, SampledTablePlant::ofEq5(LinearModelParams::fromConfig(*ctx.config, ctx.table), ctx.Ts));
}

/// The designed loop of a case's table controller; ConfigError without one.
std::pair<ControllerMaker, SampledTablePlant> caseLoopOf(const Case& c) {
    auto loop = c.vbiModel() == VbiModel::Rths
                    ? designedLoopOf(c.controllerName(), controllerContext(c.controllerName(), c.config(),
                                                                           c.engine().samplePeriod()))
                    : std::nullopt;
    if (!loop)
        throw ConfigError("controller", c.controllerName(),
                          "has no single-table law whose margins could be computed");
    return std::move(*loop);
}

/// `margins` of `vrths design`: an infinite margin is null.
JsonObject marginsJson(const LoopMargins& m) {
    JsonObject o;
    o.set("gain_db", m.gainDb).set("phase_deg", m.phaseDeg).set("delay_ms", m.delayMs);
    o.set("sensitivity_peak_db", m.sensitivityPeakDb);
    o.set("gain_crossover_hz", m.gainCrossoverHz).set("phase_crossover_hz", m.phaseCrossoverHz);
    return o;
}

}  // namespace

LoopMargins designMarginsOf(const Case& c) {
    const auto loop = caseLoopOf(c);
    return loopMargins(loop.first, loop.second);
}

double designNoiseOf(const Case& c) {
    const auto loop = caseLoopOf(c);
    return commandNoiseRms(loop.first, loop.second, SensorParams::fromConfig(c.config()));
}

JsonObject designOf(const Config& cfg) {
    const std::string name = cfg.getString("controller");
    const ControllerContext ctx = controllerContext(name, cfg, EngineParams::fromConfig(cfg).samplePeriod());
    if (vbiModelOf(name) != VbiModel::Rths)
        throw ConfigError(
            "controller", name,
            "the standard model is a vehicle-bridge coupling (vrths vbi), not a table controller");
    JsonObject report = designReport(name, ctx);
    if (const auto loop = designedLoopOf(name, ctx)) {
        try {  // the analysis runs the law: one that throws leaves the figures out, with why
            report.set("margins", marginsJson(loopMargins(loop->first, loop->second)));
            report.set("command_noise_rms",
                       commandNoiseRms(loop->first, loop->second, SensorParams::fromConfig(cfg)));
        } catch (const ConfigError&) {
            throw;
        } catch (const std::exception& e) {
            report.set("margins_unavailable", std::string(e.what()));
        }
    }
    return report;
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
    if (stop->status == RunStatus::Ok) {  // a peer that ended the run as agreed (apps/link)
        s.set("by", stop->reason).set("sample", stop->sample).set("time_s", stop->time);
        s.set("message", stop->message);
        m.set("ended", s);
    } else if (stop->status == RunStatus::Interrupted) {
        s.set("signal", stop->reason).set("during", "run").set("sample", stop->sample);
        s.set("time_s", stop->time);
        m.set("interrupted", s);
    } else {
        s.set("limit", stop->reason);
        if (!stop->quantity.empty()) s.set("quantity", stop->quantity);
        s.set("sample", stop->sample).set("time_s", stop->time);
        if (!stop->quantity.empty()) s.set("value", stop->value);  // null when not finite
        if (std::isfinite(stop->threshold)) s.set("threshold", stop->threshold);
        s.set("message", stop->message);
        m.set("interlock", s);
    }
}

void addVbiCaseFields(JsonObject& m, const Case& c) {
    const StandardVbiSetup& v = c.vbiSetup();
    const ModalBridge bridge(v.bridge, c.engine().samplePeriod());
    m.set("speed_kmh", v.vbi.speed * 3.6).set("bridge_length_m", bridge.totalLength());
    m.set("load", c.config().getString("load")).set("irregularity", c.config().getString("irregularity"));
    m.set("bridge_frequencies_hz", bridge.naturalFrequenciesHz());
}

const std::vector<std::string>& runOutputNames() {
    static const std::vector<std::string> names{"config.ini",
                                                "metrics.json",
                                                "timeseries.csv",
                                                "track_profile.csv",
                                                "results.mat",
                                                "standard/timeseries.csv",
                                                "standard/",
                                                "frames/frame_[0-9][0-9][0-9][0-9][0-9].png",
                                                "frames/",
                                                "plots/timeseries.png",
                                                "plots/timeseries.svg",
                                                "plots/"};
    return names;
}

namespace {

/// Removes dir/name (a file, its .part too; a name ending in '/' is a
/// directory, removed when empty; a file name may be an fnmatch pattern).
void removeOwned(const std::string& dir, const std::string& name) {
    std::error_code ec;
    if (!name.empty() && name.back() == '/') {
        const fs::path d = fs::path(dir) / name.substr(0, name.size() - 1);
        if (fs::is_directory(d, ec) && fs::is_empty(d, ec)) fs::remove(d, ec);
        return;  // a directory the user keeps files in stays
    }
    const fs::path p = fs::path(dir) / name;
    std::vector<fs::path> victims;
    if (name.find_first_of("*?[") == std::string::npos) {
        victims = {p, fs::path(p.string() + ".part")};
    } else if (fs::is_directory(p.parent_path(), ec)) {
        const std::string pattern = p.filename().string();
        for (const auto& e : fs::directory_iterator(p.parent_path(), ec))
            if (::fnmatch(pattern.c_str(), e.path().filename().c_str(), 0) == 0) victims.push_back(e.path());
    }
    for (const auto& v : victims) {
        if (!fs::exists(fs::symlink_status(v, ec)) || fs::is_directory(fs::symlink_status(v, ec))) continue;
        // The writers' rule (models/Files.h): a device or FIFO stays, the run
        // writes through it; of a symbolic link the regular target goes, the link stays.
        const OutputTarget target = outputTargetOf(v.string());
        if (target.writeThrough || !fs::exists(fs::symlink_status(target.path, ec))) continue;
        if (!fs::remove(target.path, ec) && ec)
            throw std::runtime_error("cannot remove " + target.path + " of an earlier run: " + ec.message());
    }
}

}  // namespace

void prepareOutputDir(const std::string& dir, const std::vector<std::string>& owned) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw ConfigError("out", dir, "cannot create the directory");
    for (const auto& name : owned) removeOwned(dir, name);
}

// --- the case -----------------------------------------------------------------

void Case::readWindows(const Config& c) {
    const double window = c.getReal("metrics.window");
    m_keepSeries = c.getFlag("metrics.keep_series");
    if (window > 0) {
        const double rows = window * m_engine.rateHz;
        if (!(rows <= 1e8) || rows < 2.0 * m_maxLag * m_engine.rateHz + 2)
            throw ConfigError(
                "metrics.window", c.getString("metrics.window"),
                "must be longer than 2 x metrics.max_lag (the J1 search) and at most 1e8 samples");
        m_windowRows = size_t(std::lround(rows));
    }
    if (!m_keepSeries && m_windowRows == 0)
        throw ConfigError("metrics.keep_series", c.getString("metrics.keep_series"),
                          "off needs metrics.window > 0 (the rows are evaluated window by window)");
    m_writeMat = writesMat(c);
    if (m_writeMat && !m_keepSeries)
        throw ConfigError("output.mat", c.getString("output.mat"),
                          "on needs the whole series in memory (metrics.keep_series = on)");
}

namespace {

/// The key a run too long to hold is blamed on: of the keys its rows grow
/// with, the one farthest above its default (value / default; the speed's
/// default / value), so that `--car.half_bogie_spacing 1e6` is named, not
/// the speed it is run at. The first of equal ones wins.
std::string longRunKey(const Config& c, CaseCommand command, const PlantParams& plant) {
    const auto number = [&c](const std::string& key, bool atDefault) {
        const ParamSpec* spec = findParameter(key);
        const std::vector<double> values =
            parseRealList(key, atDefault ? spec->defaultValue : c.getString(key));
        return std::accumulate(values.begin(), values.end(), 0.0);
    };
    std::vector<std::string> keys;
    if (command == CaseCommand::Chirp) {
        keys = {"chirp.duration", "chirp.repeat"};
    } else {
        if (plant.isCar()) keys = {"car.half_bogie_spacing", "car.half_wheelbase"};
        if (c.getString("train") != "off") keys.insert(keys.end(), {"train.cars", "train.car_length"});
        keys.insert(keys.end(), {"bridge.spans", "run.approach", "run.lead_out", "run.speed_kmh"});
    }
    keys.push_back("control.rate_hz");
    std::string worst = keys.front();
    double worstRatio = -1;
    for (const std::string& key : keys) {
        const double value = number(key, false), fallback = number(key, true);
        const double ratio = key == "run.speed_kmh" ? fallback / value : value / fallback;
        if (ratio > worstRatio || std::isnan(ratio)) {
            worst = key;
            worstRatio = std::isnan(ratio) ? INFINITY : ratio;
        }
    }
    return worst;
}

/// The most a run's rows may take in memory [bytes] (docs/PARAMETERS.md, "Bad input").
constexpr double kMaxSeriesBytes = 4.0 * 1024 * 1024 * 1024;

/// The track positions [m] a vbi run's wheels pass, checked against the
/// irregularity's coverage: from the rearmost axle's start (or the fade-in's
/// start, TrackIrregularityParams::neededFirst) to the first axle's position
/// one sample after the run's end (the last target).
std::pair<double, double> trackRangeOf(const VbiParams& vbi, const TrackIrregularityParams& irregularity,
                                       double duration, double Ts) {
    const double first = irregularity.neededFirst(vbi.frontAt(0.0) - vbi.axleOffsets.back());
    const double last = vbi.frontAt(duration + 2.0 * Ts);
    irregularity.checkCoverage(first, last);
    return {first, last};
}

}  // namespace

Case::Case(CaseCommand command, const Config& cfg, bool compareStandard)
    : m_command(command), m_cfg(std::make_shared<const Config>(cfg)) {
    if (command == CaseCommand::Seismic) {
        initSeismic(cfg);
        return;
    }
    const Config& c = *m_cfg;
    m_plant = PlantParams::fromConfig(c);
    m_sensors = SensorParams::fromConfig(c);
    m_engine = EngineParams::fromConfig(c);
    // A Config without declareAllParameters's keys (docs/examples/run_api) runs unpaced.
    m_realtime = c.has("realtime") ? RealtimeParams::fromConfig(c) : RealtimeParams{};
    m_limits = LimitParams::fromConfig(c);
    m_faults = FaultParams::fromConfig(c);
    m_controllerName = c.getString("controller");
    m_model = vbiModelOf(m_controllerName);
    m_ctx = controllerContext(m_controllerName, c, m_engine.samplePeriod());
    if (m_model != VbiModel::Rths) {
        if (m_model == VbiModel::StandardSampled && m_engine.engine != "reference")
            throw ConfigError("engine", m_engine.engine,
                              "the standard-sampled model runs on the reference engine only");
        if (command != CaseCommand::Vbi)
            throw ConfigError(
                "controller", m_controllerName,
                "the standard model is a vehicle-bridge coupling (vrths vbi), not a table controller");
    }
    // The loop's own columns (the first sample's, before the signals).
    const SpecimenDescription specimen = describeSpecimen(m_plant);
    const LoopColumns columns = specimenColumns(specimen);
    std::unique_ptr<Controller> single;  // building the law validates the controller's own keys
    const std::unique_ptr<MultiChannelController> probe =
        m_model == VbiModel::Rths ? tablesLaw(m_model, columns.numbered, RunHooks{}, single) : nullptr;
    const std::vector<std::string> ownColumns = loopOwnColumns(
        columns, size_t(m_plant.numTables()), size_t(specimen.numCoordinates()), !columns.numbered, m_faults);
    // The signals a built controller records, checked before anything is
    // written (the loop checks them again against every column at the first
    // sample: the reference's signals, an outside controller's).
    const std::vector<std::string> signals = probe ? probe->signalNames() : std::vector<std::string>{};
    checkSignalNames(signals, ownColumns, "controller");
    m_seed = (unsigned long)c.getInt("run.seed");
    m_maxLag = c.getReal("metrics.max_lag");
    readWindows(c);
    // A run whose rows could not be held is refused on the key that made it long.
    const auto lastSample = [&](const std::string& durationKey) {
        const double samples = m_duration * m_engine.rateHz;
        if (!std::isfinite(samples) || samples > 1e8) {
            const std::string key = longRunKey(c, command, m_plant);
            throw ConfigError(key, c.getString(key),
                              "gives more than 1e8 samples at control.rate_hz (the rows are kept in memory)");
        }
        const long last = std::lround(samples);
        if (last < 1)
            throw ConfigError(durationKey, c.getString(durationKey),
                              "shorter than one sample period of control.rate_hz");
        return last;
    };
    if (command == CaseCommand::Chirp) {
        m_chirp = ChirpParams::fromConfig(c);
        m_duration = m_chirp.totalDuration();
        m_lastSample = lastSample("chirp.duration");
        if (m_chirp.table > m_plant.numTables())
            throw ConfigError("chirp.table", c.getString("chirp.table"),
                              "names a table beyond the plant's " + std::to_string(m_plant.numTables()));
        const std::string w = probe->checkReference(m_chirp.f1);
        if (!w.empty()) m_warnings.push_back(w);
    } else {
        m_vbi.bridge = BridgeParams::fromConfig(c);
        m_vbi.vbi = VbiParams::fromConfig(c);
        m_vbi.irregularity = TrackIrregularityParams::fromConfig(c);
        const ModalBridge bridge(m_vbi.bridge, m_engine.samplePeriod());  // validates
        m_duration = m_vbi.vbi.duration(bridge.totalLength());
        m_lastSample = lastSample("run.speed_kmh");
        m_compare = compareStandard && m_model != VbiModel::Standard;
        if (m_compare && !m_keepSeries)
            throw ConfigError(
                "metrics.keep_series", c.getString("metrics.keep_series"),
                "off cannot compare with the standard model (the comparison needs the whole run)");
        trackRangeOf(m_vbi.vbi, m_vbi.irregularity, m_duration, m_engine.samplePeriod());
    }
    // The rows the run holds, at 8 bytes a value: the loop's own columns, the
    // controller's signals, the substructure's (vbi) and the pacer's;
    // twice that with the standard model's comparison.
    double width = double(ownColumns.size() + signals.size());
    if (command == CaseCommand::Vbi)
        width += double(m_vbi.bridge.spans.size()) + 2.0 + 3.0 * double(specimen.numWheelsets());
    if (m_realtime.enabled) width += 3.0;
    const double rows = m_keepSeries ? double(m_lastSample + 1) : double(m_windowRows);
    const double bytes = rows * width * 8.0 * (m_compare ? 2.0 : 1.0);
    if (bytes > kMaxSeriesBytes) {
        const std::string key = longRunKey(c, command, m_plant);
        char text[200];
        std::snprintf(text, sizeof text,
                      "the run would hold %.0f rows of %.0f columns in memory, %.3g bytes, more than the "
                      "bound of %.0f bytes (4 GiB)",
                      rows, width, bytes, kMaxSeriesBytes);
        throw ConfigError(key, c.getString(key), text);
    }
}

TrackProfileSample trackProfileOf(const Config& cfg) {
    const BridgeParams bridgeParams = BridgeParams::fromConfig(cfg);
    const VbiParams vbi = VbiParams::fromConfig(cfg);
    const TrackIrregularityParams params = TrackIrregularityParams::fromConfig(cfg);
    const double Ts = EngineParams::fromConfig(cfg).samplePeriod();
    const ModalBridge bridge(bridgeParams, Ts);  // validates
    const auto [first, last] = trackRangeOf(vbi, params, vbi.duration(bridge.totalLength()), Ts);
    TrackProfileSample sample;
    sample.kind = cfg.getString("irregularity");
    sample.spacing = params.kind == IrregularityKind::File ? params.measured->h : params.minWavelength / 30.0;
    if ((last - first) / sample.spacing > 2e7)
        throw ConfigError("irregularity.min_wavelength", cfg.getString("irregularity.min_wavelength"),
                          "the track profile would have more than 2e7 points");
    const TrackIrregularity irregularity(params);
    sampleProfile(irregularity, first, last, sample.spacing, sample.x, sample.z);
    return sample;
}

std::string trackProfileCsv(const TrackProfileSample& sample) {
    // The exact format: `irregularity = file` on this profile reads back these very doubles.
    std::string text = "position,elevation\n";
    for (size_t i = 0; i < sample.x.size(); ++i)
        text += formatExact(sample.x[i] + 0.0) + "," + formatExact(sample.z[i] + 0.0) + "\n";  // no -0
    return text;
}

std::unique_ptr<Controller> Case::makeController() const {
    if (m_model != VbiModel::Rths) return nullptr;
    return ControllerRegistry::instance().create(m_controllerName, m_ctx);
}

std::unique_ptr<MultiChannelController> Case::makeTablesController() const {
    if (m_model != VbiModel::Rths) return nullptr;
    return ControllerRegistry::instance().createForTables(m_controllerName, m_ctx,
                                                          size_t(m_plant.numTables()));
}

namespace {

/// The track under each table seen by the standard models (no controller):
/// each table's reference is its own displacement.
class StandardTrack : public ReferenceSource {
public:
    explicit StandardTrack(size_t tables) : m_tables(tables) {}
    double reference(long, double, const Measurement& y) override { return y.x_table; }
    size_t channels() const override { return m_tables; }
    void references(long, double, const Measurement* y, double* xr) override {
        for (size_t j = 0; j < m_tables; ++j) xr[j] = y[j].x_table;
    }

private:
    size_t m_tables;
};

/// `none` on every table (the standard models' loops record only).
std::unique_ptr<MultiChannelController> noneOnTables(size_t tables) {
    std::vector<std::unique_ptr<Controller>> laws;
    for (size_t j = 0; j < tables; ++j) laws.push_back(std::make_unique<NoneController>());
    return std::make_unique<DecentralizedController>(std::move(laws));
}

}  // namespace

LoopColumns specimenColumns(const SpecimenDescription& specimen) {
    LoopColumns c;
    c.numbered = specimen.numWheelsets() > 1;
    for (const std::string& name : specimen.coordinateNames()) {
        c.displacements.push_back(name);
        // x_<body> -> a_<body>, theta_<body> -> alpha_<body>
        c.accelerations.push_back(name.rfind("theta_", 0) == 0 ? "alpha_" + name.substr(6)
                                                               : "a_" + name.substr(2));
    }
    return c;
}

std::unique_ptr<MultiChannelController> Case::tablesLaw(VbiModel model, bool numbered, const RunHooks& hooks,
                                                        std::unique_ptr<Controller>& single) const {
    if (model != VbiModel::Rths) return noneOnTables(size_t(m_plant.numTables()));
    if (hooks.controller) return std::make_unique<DecentralizedController>(*hooks.controller);
    if (numbered) return makeTablesController();
    single = makeController();  // the one table's law, its signals unnumbered
    return std::make_unique<DecentralizedController>(*single);
}

namespace {

/// Thrown at a checkpoint of the post-run metrics when a stop request came
/// after the loop ended (Case::execute); not a std::exception, so that no
/// handler of a metric's own failure takes it.
struct MetricsInterrupted {};

/// Writes a file's data to the disk now (fsync, through a descriptor of its
/// own), so that the commit at the end, after the metrics, has little left
/// to wait for; a failure shows again at the commit's own fsync.
void syncToDisk(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

/// The command's RMS [m] and peak rate [m/s] as recorded (u_cmd; with
/// several tables the worst table's).
void addCommandMetrics(JsonObject& m, const TimeSeries& ts, double Ts) {
    if (ts.rows() < 2) return;
    std::vector<std::string> columns;
    if (ts.column("u_cmd") >= 0) columns.push_back("u_cmd");
    for (int j = 1; ts.column("u_cmd_" + std::to_string(j)) >= 0; ++j)
        columns.push_back("u_cmd_" + std::to_string(j));
    if (columns.empty()) return;
    double rms = 0, rate = 0;
    for (const auto& name : columns) {
        const std::vector<double> u = ts.get(name);
        double sum = 0;
        for (size_t k = 0; k < u.size(); ++k) {
            sum += u[k] * u[k];
            if (k > 0) rate = std::max(rate, std::abs(u[k] - u[k - 1]) / Ts);
        }
        rms = std::max(rms, std::sqrt(sum / double(u.size())));
    }
    m.set("command_rms", rms).set("command_rate_peak", rate);
}

/// The fields every run's metrics.json starts with.
JsonObject runMetrics(const char* command, const Case& c, const LoopResult& run, const RunHooks& hooks) {
    JsonObject m;
    m.set("command", command).set("status", statusName(run.stats.status));
    if (!run.stats.message.empty()) m.set("message", run.stats.message);
    addStopRecord(m, run.stop);
    m.set("controller", hooks.controller ? hooks.controllerName : c.controllerName());
    if (!hooks.controller && c.vbiModel() == VbiModel::Rths)
        m.set("controller_uses_specimen", c.usesSpecimen());
    if (hooks.reference) m.set("reference", hooks.referenceName);
    m.set("engine", run.stats.engine);
    // The Simbody this binary runs with, whichever engine ran, so that
    // timings of different builds are told apart (apps/engines/SimbodyBuild.h).
    m.set("engine_build", simbodyBuild().build).set("simbody_version", simbodyBuild().version);
    m.set("specimen", c.plant().hasSpecimen());
    if (c.plant().isCar()) m.set("specimen_kind", "car").set("tables", c.plant().tables);
    m.set("sensors_noise", SensorParams::fromConfig(c.config()).noise);
    m.set("sample_rate_hz", c.engine().rateHz).set("samples", run.samples);
    m.set("simulated_time_s", run.stats.simulatedTime);
    return m;
}

/// The car's table: table.scale as the run resolved it (`auto`: 2 per wheel
/// set on the platen, models/TableScale.h), each table's force capacity
/// A_p p_s and the peak actuator force against it (the force margin the
/// summary prints).
void addTableForceMargin(JsonObject& m, const Case& c) {
    const TableParams& t = c.plant().table;  // scale folded in
    const double capacity = t.pistonArea * t.supplyPressure;
    m.set("table_scale", tableScale(c.config())).set("table_scale_auto", tableScaleIsAuto(c.config()));
    m.set("table_force_capacity_N", capacity);
    const auto& j = m.json();
    if (!j.contains("max_abs_F_actuator_per_table")) return;
    double F = 0;
    for (const auto& f : j.at("max_abs_F_actuator_per_table")) F = std::max(F, f.get<double>());
    m.set("max_abs_F_actuator_N", F).set("force_capacity_fraction", F / capacity);
}

void addEngineCounts(JsonObject& m, const FaultParams& faults, const LoopResult& run) {
    const EngineStats& stats = run.stats;
    m.set("valve_saturation_count", run.saturated);
    m.set("valve_clamped_evaluations", stats.clampedEvaluations);
    if (faults.dropProbability > 0) m.set("dropped_samples", run.dropped);
    if (faults.overrunProbability > 0) m.set("controller_overruns", run.overruns);
    m.set("integrator_steps", stats.steps).set("realizations", stats.realizations);
    m.set("wall_time_s", stats.wallSeconds);
    m.set("real_time_factor", stats.wallSeconds > 0 ? stats.simulatedTime / stats.wallSeconds : 0.0);
}

}  // namespace

/// One run of a case (Case::run, runOn), one job per member: the inputs
/// written, the loops streamed to their files, the metrics of each command,
/// the comparison with the standard model, and the outputs committed.
struct CaseExecution {
    CaseExecution(const Case& c, const PlantParams& simulated, const RunOutput* out,
                  const ProgressCallback& progress, const RunHooks& hooks)
        : c(c),
          simulated(simulated),
          out(out),
          progress(progress),
          hooks(hooks),
          writing(out && !out->dir.empty()),
          dir(writing ? out->dir : ""),
          specimen(describeSpecimen(c.m_plant)),
          columns(specimenColumns(specimen)),
          tables(c.m_plant.numTables()),
          Ts(c.m_engine.samplePeriod()),
          windows(c.m_command == CaseCommand::Chirp, columns, trackedTables(c), Ts, c.m_maxLag) {}

    /// The tables a run's windows evaluate: every one, or a chirp's driven one.
    static std::vector<int> trackedTables(const Case& c) {
        if (c.m_command == CaseCommand::Chirp && c.m_chirp.table > 0) return {int(c.m_chirp.table) - 1};
        std::vector<int> all(size_t(c.m_plant.numTables()));
        std::iota(all.begin(), all.end(), 0);
        return all;
    }

    void writeInputs() {
        std::error_code ec;
        dirExisted = fs::exists(dir, ec);
        prepareOutputDir(dir, runOutputNames());
        writeFileAtomically(dir + "/config.ini", out->configHeader + c.m_cfg->toIni());
        if (c.m_command == CaseCommand::Vbi && c.m_vbi.irregularity.kind != IrregularityKind::None)
            writeFileAtomically(dir + "/track_profile.csv", trackProfileCsv(trackProfileOf(*c.m_cfg)));
    }

    /// One loop on the tables: the case's own (own: its windows and, with
    /// realtime = on, its pacer) or the comparison's standard model (the
    /// reference solution, unpaced after it). The tables' law (tablesLaw),
    /// their references (the chirp, the standard model's track or the bridge
    /// substructure), sensors, limits and faults (RTHS only), run on the
    /// model's engine, the rows streamed to csvPath.
    LoopResult runLoop(VbiModel model, const std::string& csvPath, const std::string& label, bool own) {
        std::unique_ptr<CsvStream> csv;
        if (writing && out->timeseries) csv = std::make_unique<CsvStream>(csvPath);
        // Made here, in the thread that runs the loop: realtime.priority applies to it.
        std::unique_ptr<WallClockPacer> pacer;
        if (own && c.m_realtime.enabled) pacer = std::make_unique<WallClockPacer>(Ts, c.m_realtime);
        const size_t N = size_t(simulated.numTables());
        const LoopColumns loopColumns = specimenColumns(describeSpecimen(simulated));
        std::unique_ptr<Controller> single;  // nominal design, fresh state
        const std::unique_ptr<MultiChannelController> law =
            c.tablesLaw(model, loopColumns.numbered, hooks, single);
        // The tables' references: the chirp (or the caller's), the standard
        // model's track, or the bridge substructure (the caller's, or the
        // simulated specimen's: its interface force uses the simulated masses).
        std::unique_ptr<ReferenceSource> source;
        if (c.m_command == CaseCommand::Chirp && !hooks.reference)
            source = std::make_unique<DrivenTables>(
                [chirp = c.m_chirp](long, double t) { return chirp.at(t); }, N, c.m_chirp.table);
        else if (model == VbiModel::Standard)
            source = std::make_unique<StandardTrack>(N);
        else if (c.m_command == CaseCommand::Vbi &&
                 (model == VbiModel::StandardSampled || !hooks.substructure))
            source = std::make_unique<VbiSubstructure>(c.m_vbi.bridge, c.m_vbi.vbi, simulated,
                                                       c.m_vbi.irregularity, Ts);
        // Case::run admits a reference to a chirp case only, a substructure to a vbi case only.
        ReferenceSource* reference = source            ? source.get()
                                     : hooks.reference ? hooks.reference
                                                       : hooks.substructure;
        // The standard models have ideal sensors; the continuous one has no
        // table and so no limits (it is the reference solution); numerical
        // checks and stop requests stay.
        SensorParams sensors = c.m_sensors;
        if (model != VbiModel::Rths) sensors.noise = false;
        SampledLoop loop(*law, *reference, sensors, c.m_seed, loopColumns);
        if (model == VbiModel::Rths) {
            loop.setLimits(c.m_limits);
            loop.setFaults(c.m_faults);
        }
        loop.streamTo(csv.get());
        loop.paceWith(pacer.get());
        if (progress)
            loop.progress = [this, label](long k, double t) { progress(label, k, t, c.m_duration); };
        if (own && c.m_windowRows > 0)
            loop.setWindows(
                c.m_windowRows, c.m_keepSeries,
                [this](const TimeSeries& ts, size_t first, size_t count) { windows.add(ts, first, count); });
        LoopResult r;
        r.stats = model == VbiModel::Standard
                      ? runStandardEngine(c.m_engine, simulated, c.m_vbi, loop, c.m_lastSample)
                  : model == VbiModel::StandardSampled
                      ? runSampledStandardEngine(c.m_engine, simulated, loop, c.m_lastSample)
                      : runEngine(c.m_engine, simulated, loop, c.m_lastSample);
        if (loop.refusal()) std::rethrow_exception(loop.refusal());  // a signal's name: bad input, no row
        loop.endWindows();
        r.series = loop.series();
        r.samples = loop.samples();
        r.stop = loop.stop();
        r.saturated = loop.valveSaturatedSamples();
        r.dropped = loop.droppedSamples();
        r.overruns = loop.overruns();
        if (pacer) {
            r.realtime = pacer->metrics();
            r.realtimeRefusals = pacer->outcome().refusals;
        }
        // Whatever was recorded is kept, also after a trip or a signal: the
        // rows are written now (a write error ends the run here, nothing
        // committed) and renamed to PATH once metrics.json is written.
        if (csv) {
            csv->flush();
            syncToDisk(csv->partPath());
            streams.push_back(std::move(csv));
        }
        return r;
    }

    /// The case's own run (a bad signal name refused at its first sample leaves nothing behind).
    LoopResult runCase(const std::string& controllerName) {
        try {
            return runLoop(
                c.m_model, dir + "/timeseries.csv",
                std::string(commandName(c.m_command)) + " " + controllerName + "/" + c.m_engine.engine, true);
        } catch (const ConfigError&) {
            // Refused before its first row (an outside controller's signal
            // names, SampledLoop::refusal): bad input leaves nothing behind.
            if (writing) {
                std::error_code ec;
                for (const auto& name : runOutputNames()) removeOwned(dir, name);
                if (!dirExisted && fs::is_empty(dir, ec)) fs::remove(dir, ec);
            }
            throw;
        }
    }

    /// A stop request that comes after the loop ended (a loop that ended on
    /// one has answered it): the metrics still to compute are abandoned at
    /// the next checkpoint, each a bounded step (the metrics are O(n log n)).
    void checkpoint() const {
        if (!signalAnswered && interruptSignal() != 0) throw MetricsInterrupted{};
    }

    /// What a run's metrics read: without the series (metrics.keep_series =
    /// off) the windows.
    RunRecord record(const LoopResult& run) const {
        return {specimen, columns, tables, Ts, c.m_maxLag, run.series, windows, c.m_keepSeries, run.samples};
    }

    /// The FEI over the chirp's band (docs/MODEL.md section 9) of x_table
    /// against x_ref; a run stopped within its first samples has no content there.
    void addFei(JsonObject& to, const std::vector<double>& xm, const std::vector<double>& xd,
                const LoopResult& run) const {
        checkpoint();  // once per table
        try {
            const FrequencyEvaluation fei = frequencyEvaluationIndex(xm, xd, Ts, c.m_chirp.f0, c.m_chirp.f1);
            JsonObject f;
            f.set("amplitude", fei.amplitude).set("phase_deg", fei.phaseDeg);
            f.set("equivalent_frequency_hz", fei.equivalentFrequency).set("delay_ms", fei.delayMs);
            to.set("FEI", f);
            to.set("FEI_amplitude", fei.amplitude)
                .set("FEI_phase_deg", fei.phaseDeg)
                .set("FEI_delay_ms", fei.delayMs);
        } catch (const std::invalid_argument& ex) {
            // Another reference need not fill the chirp's band.
            if (run.stats.status == RunStatus::Ok && !hooks.reference) throw;
            to.set("FEI_unavailable", ex.what());
        }
    }

    void vbiMetrics(JsonObject& m, const LoopResult& run) const {
        addVbiCaseFields(m, c);
        if (run.samples >= 2) addVbiPeaks(m, record(run), c.m_vbi.bridge.numSpans());
    }

    /// The standard model's run beside the case's and the errors of the
    /// case's tables against it ("standard"); an incomplete comparison sets
    /// the run's status.
    void compare(JsonObject& m, RunResult& result, RunStatus& status, std::string& message) {
        if (writing) prepareOutputDir(dir + "/standard");
        result.standard =
            std::make_shared<LoopResult>(runLoop(VbiModel::Standard, dir + "/standard/timeseries.csv",
                                                 "vbi standard/" + c.m_engine.engine, false));
        const LoopResult& standard = *result.standard;
        if (standard.stats.status == RunStatus::Interrupted) signalAnswered = true;
        JsonObject s;
        s.set("status", statusName(standard.stats.status));
        addStopRecord(s, standard.stop);
        if (standard.stats.status == RunStatus::Ok && standard.series.rows() == result.run.series.rows()) {
            addStandardComparison(m, s, record(result.run), standard.series);
        } else {
            s.set("message", standard.stats.message);
            // The comparison is incomplete: the run's status says why.
            status = standard.stats.status == RunStatus::Ok ? RunStatus::Interlock : standard.stats.status;
            message = "standard model: " + standard.stats.message;
            m.set("status", statusName(status)).set("message", message);
        }
        s.set("wall_time_s", standard.stats.wallSeconds);
        m.set("standard", s);
    }

    /// The command's figures, the tables' force margin and the designed
    /// loop's noise figure. The latter runs fresh instances of the law: only
    /// after a run whose law ran to the end (a law that threw or tripped the
    /// run is not run again outside the loop's guard), and a law that throws
    /// there leaves the figure out with why.
    void commandMetrics(JsonObject& m, const LoopResult& run) const {
        if (c.m_keepSeries) addCommandMetrics(m, run.series, Ts);
        if (columns.numbered) addTableForceMargin(m, c);
        checkpoint();
        if (hooks.controller || run.stats.status != RunStatus::Ok || c.m_model != VbiModel::Rths) return;
        if (const auto loop = designedLoopOf(c.m_controllerName, c.m_ctx)) {
            try {
                m.set("command_noise_rms", commandNoiseRms(loop->first, loop->second, c.m_sensors));
            } catch (const std::exception& e) {
                m.set("command_noise_unavailable", std::string(e.what()));
            }
        }
    }

    /// What the run itself counted stays after a stop request during the
    /// metrics; what would have come from its rows does not.
    JsonObject interruptedMetrics(const LoopResult& run, RunStatus& status, std::string& message) const {
        const std::string name = signalName(interruptSignal());
        JsonObject m = runMetrics(commandName(c.m_command), c, run, hooks);
        status = RunStatus::Interrupted;
        message = "interrupted by " + name + " during the metrics";
        m.set("status", statusName(status)).set("message", message);
        JsonObject s;
        s.set("signal", name).set("during", "metrics").set("sample", run.samples - 1);
        s.set("time_s", run.samples > 0 ? double(run.samples - 1) * Ts : 0.0);
        m.set("interrupted", s);
        if (c.m_command == CaseCommand::Vbi) addVbiCaseFields(m, c);
        return m;
    }

    /// timeseries.csv is renamed into place last: beside it every other
    /// output is complete, and a run killed before leaves only .part rows
    /// (and perhaps metrics.json), never a complete-looking series alone.
    void commit(const RunResult& result) {
        try {
            if (c.m_writeMat) writeRunMat(dir + "/" + kMatFileName, result, *c.m_cfg, out->timeseries);
            result.metrics.write(dir + "/metrics.json");
            for (auto it = streams.rbegin(); it != streams.rend(); ++it) (*it)->commit();
        } catch (...) {
            // An output or the rows could not all be written: none of the
            // others then (a status never describes rows that are not there).
            // removeOwned's rule: a device or FIFO the user named stays.
            try {
                removeOwned(dir, "metrics.json");
                removeOwned(dir, kMatFileName);
            } catch (const std::exception&) {  // the write's own error is the one to report
            }
            throw;
        }
    }

    RunResult execute() {
        if (writing) writeInputs();
        RunResult result;
        result.command = commandName(c.m_command);
        // The configured controller's design warnings are not an outside controller's.
        if (!hooks.controller) result.warnings = c.m_warnings;
        if (hooks.controller && c.m_command == CaseCommand::Chirp) {
            const std::string w = hooks.controller->checkReference(c.m_chirp.f1);
            if (!w.empty()) result.warnings.push_back(w);
        }
        result.run = runCase(hooks.controller ? hooks.controllerName : c.m_controllerName);
        const LoopResult& run = result.run;
        JsonObject m = runMetrics(result.command.c_str(), c, run, hooks);
        RunStatus status = run.stats.status;
        std::string message = run.stats.message;
        signalAnswered = run.stats.status == RunStatus::Interrupted;
        try {
            checkpoint();
            if (c.m_command == CaseCommand::Chirp) {
                addChirpMetrics(m, record(run), c.m_chirp,
                                [&](JsonObject& to, const std::vector<double>& xm,
                                    const std::vector<double>& xd) { addFei(to, xm, xd, run); });
            } else {
                vbiMetrics(m, run);
                checkpoint();  // before the comparison's run
                if (c.m_compare && status == RunStatus::Ok) compare(m, result, status, message);
            }
            checkpoint();
            commandMetrics(m, run);
            checkpoint();  // the last: from here on the outputs are written whole
        } catch (const MetricsInterrupted&) {
            m = interruptedMetrics(run, status, message);
        }
        if (c.m_windowRows > 0) m.set("windows", windows.windows());
        addEngineCounts(m, c.m_faults, run);
        if (run.realtime) m.set("realtime", *run.realtime);
        if (hooks.addMetrics) hooks.addMetrics(m);
        for (const auto& refusal : run.realtimeRefusals)
            result.warnings.push_back("realtime.priority " + std::to_string(c.m_realtime.priority) + ": " +
                                      refusal + "; the run went on at " +
                                      (*run.realtime).json().at("scheduler").get<std::string>());
        result.status = status;
        result.message = message;
        result.metrics = std::move(m);
        if (writing) commit(result);
        return result;
    }

    const Case& c;
    const PlantParams& simulated;
    const RunOutput* out;
    const ProgressCallback& progress;
    const RunHooks& hooks;
    const bool writing;
    const std::string dir;
    bool dirExisted = false;
    const SpecimenDescription specimen;
    const LoopColumns columns;
    const int tables;
    const double Ts;
    RunWindows windows;
    std::vector<std::unique_ptr<CsvStream>> streams;  // committed last, the run's own the very last
    bool signalAnswered = false;
};

RunResult Case::run(const RunOutput& out, const ProgressCallback& progress, const RunHooks& hooks) const {
    if (m_command == CaseCommand::Seismic) return runSeismic(nullptr, out, progress, hooks);
    if (hooks.controller && m_model != VbiModel::Rths)
        throw ConfigError("controller", m_controllerName,
                          "the standard models have no table controller to replace");
    if (hooks.reference && m_command != CaseCommand::Chirp)
        throw ConfigError(
            "reference", hooks.referenceName,
            "only a chirp case takes another reference (a vbi case's is the bridge substructure)");
    // The tables' checks of the hooks, before anything is written.
    const size_t tables = size_t(m_plant.numTables());
    if (hooks.controller && tables > 1)
        throw ConfigError("controller", hooks.controllerName,
                          "one outside controller cannot run " + std::to_string(tables) + " tables");
    const auto checkChannels = [&](const ReferenceSource* source, const std::string& name) {
        if (source && source->channels() != tables)
            throw ConfigError("specimen", m_cfg->getString("specimen"),
                              name + " gives " + std::to_string(source->channels()) +
                                  " table(s) a reference, the plant has " + std::to_string(tables));
    };
    checkChannels(hooks.reference, hooks.referenceName);
    if (hooks.substructure && (m_command != CaseCommand::Vbi || m_model != VbiModel::Rths || m_compare))
        throw ConfigError("controller", m_controllerName,
                          "another substructure drives a vbi case's table controller only, without the "
                          "comparison");
    checkChannels(hooks.substructure, "the substructure");
    return CaseExecution(*this, m_plant, &out, progress, hooks).execute();
}

RunResult Case::runOn(const PlantParams& simulated, const RunHooks& hooks) const {
    if (m_command == CaseCommand::Seismic) return runSeismic(&simulated, {}, {}, hooks);
    return CaseExecution(*this, simulated, nullptr, {}, hooks).execute();
}

}  // namespace vrths
