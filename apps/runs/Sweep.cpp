#include "Sweep.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <set>
#include <sstream>

#include "Batch.h"
#include "Seismic.h"
#include "bridge/BridgeParams.h"
#include "bridge/VbiParams.h"
#include "controllers/Controller.h"
#include "controllers/loop/Interrupt.h"
#include "models/Files.h"
#include "models/Json.h"
#include "models/Numbers.h"
#include "models/TimeSeries.h"

namespace fs = std::filesystem;

namespace vrths {

namespace {

/// A record the sweep left in a case directory, "" when it is missing or
/// unreadable (the case then runs again).
std::string recordText(const std::string& path) {
    try {
        return readFile(path, "record");
    } catch (const ConfigError&) {
        return "";
    }
}

/// Checks of a case beyond single keys: the controller exists, a standard
/// model only for vbi, vbi's bridge and run parameters.
void validateCase(CaseCommand command, const Config& cfg) {
    const std::string controller = cfg.getString("controller");
    if (vbiModelOf(controller) == VbiModel::Rths) {
        ControllerRegistry::instance().require(controller);
    } else if (command != CaseCommand::Vbi) {
        throw ConfigError("controller", controller, "the standard model is for command = vbi only");
    }
    if (command == CaseCommand::Vbi) {
        BridgeParams::fromConfig(cfg);
        VbiParams::fromConfig(cfg);
    }
}

/// A case record read back from the text kept as its metrics.json (a
/// finished case's, a worker rank's report) and its exit status; *known:
/// whether the text is complete JSON with a status.
CaseRecord recordOf(const std::string& metricsText, ExitStatus code, bool* known = nullptr) {
    CaseRecord r;
    r.exitCode = code;
    std::string status;
    try {
        r.metrics = flattenMetrics(metricsText, &status);
    } catch (const std::exception&) {
    }
    const std::optional<RunStatus> s = statusFromName(status);
    if (known) *known = s.has_value();
    r.status = s.value_or(RunStatus::Error);
    if (r.status == RunStatus::Crashed && r.metrics.count("signal"))
        r.signal = recordedExitCode(r.metrics, "signal");
    r.metrics.erase("sweep_exit_code");
    return r;
}

/// sweep.json: the exit status and, for a crash, the signal.
JsonObject sweepRecord(ExitStatus code, int signal) {
    JsonObject j;
    j.set("exit_code", int(code));
    if (signal) j.set("signal", signal).set("signal_name", signalName(signal));
    return j;
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string r = "\"";
    for (char ch : s) r += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return r + "\"";
}

// What estimatedBytes counts (docs/SWEEPS.md, "Disk space"): measured on
// runs of the reference engine with the defaults.
constexpr double kChirpColumns = 18;      // the fewest a chirp records (quarter vehicle; car 57)
constexpr double kVbiColumns = 25;        // the fewest a vbi run records (quarter vehicle; car 73)
constexpr double kSeriesValueBytes = 10;  // a value and its comma (%.10g of noisy signals: 12-13)
constexpr double kMetricsBytes = 1100;    // metrics.json (1.2 KB for a chirp, 1.5-2 KB for vbi)
constexpr double kSweepRecordBytes = 20;  // sweep.json, {"exit_code": 0}
constexpr double kResultsRowBytes = 100;  // a row of results.csv (its metrics: 20 and more values)

/// The rows of time series a case records: its samples (and the standard
/// model's, comparing); 0 for a case its run will refuse (chirp.f1 below
/// chirp.f0: bad-input when it runs, nothing recorded).
double seriesRowsOf(CaseCommand command, bool compareStandard, const Config& cfg) {
    try {
        const double rate = EngineParams::fromConfig(cfg).rateHz;
        if (command != CaseCommand::Vbi)
            return std::floor(ChirpParams::fromConfig(cfg).totalDuration() * rate) + 1;
        const double length = BridgeParams::fromConfig(cfg).totalLength();
        const double rows = std::floor(VbiParams::fromConfig(cfg).duration(length) * rate) + 1;
        return compareStandard && vbiModelOf(cfg.getString("controller")) == VbiModel::Rths ? 2 * rows : rows;
    } catch (const ConfigError&) {
        return 0;
    }
}

/// bytes rounded up to whole blocks of `block` (an empty file takes none).
double inBlocks(double bytes, double block) { return std::ceil(bytes / block) * block; }

/// bytes in binary units, three digits: "812 B", "31.4 KiB", "18.6 PiB".
std::string bytesText(double bytes) {
    static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    size_t u = 0;
    while (bytes >= 1024 && u + 1 < std::size(units)) {
        bytes /= 1024;
        ++u;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, u == 0 || bytes >= 100 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
    return buf;
}

/// The file system holding path, or the nearest existing directory above it
/// (what DIR will be made on): false when none can be asked.
bool fileSystemOf(const std::string& path, struct statvfs& vfs) {
    fs::path p = fs::absolute(path);
    for (;;) {
        if (::statvfs(p.c_str(), &vfs) == 0) return true;
        if (!p.has_relative_path()) return false;
        p = p.parent_path();
    }
}

/// Whether every case's value of axis a is a number (a double column of
/// results.mat, a table of its own in summary.md).
bool isNumericAxis(const Study& s, size_t a) {
    for (const auto& values : s.cases)
        if (!readReal(values[a])) return false;
    return true;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

SaveMode saveModeOf(const std::string& name) {
    return name == "summary" ? SaveMode::Summary : name == "all" ? SaveMode::All : SaveMode::Metrics;
}

SaveMode saveModeOf(const Study& study, const Config& base) {
    std::string save = base.getString("sweep.save");
    for (const auto& [k, v] : study.base)
        if (k == "sweep.save") save = v;
    return saveModeOf(save);
}

bool writesMatOf(const Study& study, const Config& base) {
    Config c = base;
    for (const auto& [k, v] : study.base)
        if (k == "output.mat") c.set(k, v);
    return writesMat(c);
}

Sweep::Sweep(Study study, Config base, SweepOutput output, std::set<std::string> baseKeys)
    : m_study(std::move(study)),
      m_base(std::move(base)),
      m_baseKeys(std::move(baseKeys)),
      m_out(std::move(output)) {
    const size_t n = m_study.cases.size();
    m_width = std::max<size_t>(4, std::to_string(n == 0 ? 0 : n - 1).size());
    m_records.resize(n);
    // Every case's configuration, before anything is written.
    const bool series = !m_out.dir.empty() && m_out.save == SaveMode::All;
    if (series) m_seriesRows.resize(n);
    for (size_t c = 0; c < n; ++c) {
        try {
            const Config cfg = caseConfig(c);
            validateCase(m_study.command, cfg);
            if (series) m_seriesRows[c] = seriesRowsOf(m_study.command, m_study.compareStandard, cfg);
        } catch (const ConfigError& e) {
            throw ConfigError(std::string(e.what()) + " (case " + std::to_string(c) + " of " +
                              m_study.source + ")");
        }
    }
}

std::string Sweep::caseId(size_t c) const {
    const std::string s = std::to_string(c);
    return std::string(m_width > s.size() ? m_width - s.size() : 0, '0') + s;
}

std::string Sweep::caseDir(size_t c) const { return m_out.dir + "/cases/" + caseId(c); }

std::string Sweep::caseIni(size_t c) const {
    std::string s = "# vrths sweep case " + caseId(c) + "\ncommand = " + commandName(m_study.command) + "\n";
    if (m_study.compareStandard) s += "compare_standard = on\n";
    for (const auto& [k, v] : m_study.base)
        if (k != "sweep.save") s += k + " = " + v + "\n";  // what is kept does not change the case
    for (const auto& [k, v] : m_study.caseValues(c)) s += k + " = " + v + "\n";
    return s;
}

Config Sweep::caseConfig(size_t c) const {
    Config cfg = m_base;
    std::set<std::string> given =
        m_baseKeys;  // the keys set for the case, its command's defaults beneath them
    for (const auto& [k, v] : m_study.base) cfg.set(k, v), given.insert(k);
    for (const auto& [k, v] : m_study.caseValues(c)) cfg.set(k, v), given.insert(k);
    if (m_study.command == CaseCommand::Vbi || m_study.command == CaseCommand::Chirp) return cfg;
    // The base's own keys: those off their defaults (what --config FILE, the
    // command line or Python's base set), as a case's own process sees them given.
    const Config defaults;
    for (const auto& [k, v] : m_base.values())
        if (!defaults.has(k) || defaults.getString(k) != v) given.insert(k);
    return withCaseDefaults(m_study.command, std::move(cfg), given);
}

bool Sweep::writesCaseDirs() const {
    return !m_out.dir.empty() && (m_out.save != SaveMode::Summary || m_out.childProcesses);
}

bool Sweep::keepsCaseFiles() const { return !m_out.dir.empty() && m_out.save != SaveMode::Summary; }

double Sweep::estimatedBytes(double block, size_t* counted) const {
    if (counted) *counted = 0;
    if (m_out.dir.empty() || numCases() == 0) return 0;
    std::error_code ec;
    const bool resumed = fs::is_directory(m_out.dir + "/cases", ec);
    const bool records = keepsCaseFiles();
    double perCase = kResultsRowBytes;
    if (records) {
        perCase += block;  // the directory
        perCase += inBlocks(double(caseIni(0).size()), block);
        perCase += inBlocks(double(m_out.configHeader.size() + caseConfig(0).toIni().size()), block);
        perCase += inBlocks(kMetricsBytes, block) + inBlocks(kSweepRecordBytes, block);
    }
    const double columns = m_study.command == CaseCommand::Vbi ? kVbiColumns : kChirpColumns;
    double bytes = 0;
    for (size_t c = 0; c < numCases(); ++c) {
        if (resumed && fs::exists(caseDir(c) + "/sweep.json", ec)) continue;  // finished: its bytes are there
        bytes += perCase;
        if (counted) ++*counted;
        if (records && !m_seriesRows.empty())
            bytes += inBlocks(m_seriesRows[c] * columns * kSeriesValueBytes, block);
    }
    return bytes;
}

void Sweep::createDirectory(const std::string& studyFile) const {
    const std::string& dir = m_out.dir;
    struct statvfs vfs {};
    if (fileSystemOf(dir, vfs)) {
        const double block = vfs.f_frsize ? double(vfs.f_frsize) : double(vfs.f_bsize);
        size_t cases = 0;
        const double free = double(vfs.f_bavail) * block, needed = estimatedBytes(block, &cases);
        if (needed > free)
            throw ConfigError(
                "out", dir,
                "the sweep needs about " + bytesText(needed) + " (" + std::to_string(cases) +
                    " cases to run, estimated as docs/SWEEPS.md says) but its file system has " +
                    bytesText(free) + " free");
    }
    std::error_code ec;
    fs::create_directories(writesCaseDirs() ? dir + "/cases" : dir, ec);
    if (ec || !fs::is_directory(dir)) throw ConfigError("out", dir, "cannot create the directory");
    if (!studyFile.empty()) writeFileAtomically(dir + "/study.ini", readFile(studyFile, "study"));
}

bool Sweep::loadFinished(size_t c) {
    if (!keepsCaseFiles()) return false;  // nothing of a case was kept
    const std::string d = caseDir(c);
    // sweep.json is written last: a case killed (or its sweep) before it is not finished.
    if (!fs::exists(d + "/metrics.json") || !fs::exists(d + "/sweep.json") ||
        recordText(d + "/case.ini") != caseIni(c))
        return false;
    CaseRecord r;
    try {
        const auto sweepRecord = flattenMetrics(recordText(d + "/sweep.json"));
        if (!sweepRecord.count("exit_code")) return false;
        bool known = false;
        r = recordOf(recordText(d + "/metrics.json"), ExitStatus(recordedExitCode(sweepRecord, "exit_code")),
                     &known);
        if (!known) return false;  // half-written: run again
    } catch (const std::exception&) {
        return false;
    }
    if (r.status == RunStatus::Interrupted) return false;
    // With sweep.save = all a case that ran (not one rejected before) keeps its time series.
    const bool ran =
        r.status != RunStatus::BadInput && r.status != RunStatus::Error && r.status != RunStatus::Crashed;
    if (m_out.save == SaveMode::All && ran && !fs::exists(d + "/timeseries.csv")) return false;
    m_records[c] = r;
    return true;
}

std::vector<size_t> Sweep::pendingCases() {
    std::vector<size_t> pending;
    for (size_t c = 0; c < numCases(); ++c)
        if (!loadFinished(c)) pending.push_back(c);
    return pending;
}

void Sweep::prepareCase(size_t c) const {
    if (!writesCaseDirs()) return;
    const std::string d = caseDir(c);
    std::error_code ec;
    fs::remove_all(d, ec);
    fs::create_directories(d);
    writeFileAtomically(d + "/case.ini", caseIni(c));
}

void Sweep::prepareOnWorker(size_t c) const {
    if (!writesCaseDirs()) return;
    fs::create_directories(caseDir(c));
    if (!fs::exists(caseDir(c) + "/case.ini")) prepareCase(c);
}

CaseOutcome Sweep::runInProcess(size_t c) {
    const std::string d = caseDir(c);
    const bool keep = keepsCaseFiles();
    std::string text, log;
    ExitStatus code = kExitOk;
    std::optional<RunResult> result;
    try {
        const Case run(m_study.command, caseConfig(c), m_study.compareStandard);
        for (const auto& w : run.warnings()) log += "vrths: warning: " + w + "\n";
        RunOutput out;
        if (keep) {
            out.dir = d;
            out.configHeader = m_out.configHeader;
            out.timeseries = m_out.save == SaveMode::All;
        }
        // no progress callback: the sweep reports per case
        result = run.run(out);
        if (result->status == RunStatus::Interrupted) {
            discardUnfinished(c);  // the case did not finish
            CaseOutcome o;
            o.interrupted = true;
            o.run = std::move(result);
            return o;
        }
        // Flattened from the JSON text, as a child's metrics.json is: the same digits.
        text = result->metrics.str();
        // What `vrths chirp|vbi` returns: the run's own stop first, then the comparison's.
        code = exitStatusFor(result->run.stats.status != RunStatus::Ok ? result->run.stats.status
                                                                       : result->status);
    } catch (const std::exception& e) {
        const Failure f = failureOf(e);
        code = f.status;
        log += f.message + "\n";
        result.emplace();
        result->command = commandName(m_study.command);
        result->message = e.what();
    }
    if (keep && !log.empty()) writeFileAtomically(d + "/log.txt", log);
    CaseOutcome o = record(c, code, 0, text);
    if (text.empty()) {  // it did not run: its result is the record
        result->status = m_records[c].status;
        result->metrics = JsonObject(parseJson(o.metricsText, "the sweep's record"));
    }
    o.run = std::move(result);
    return o;
}

CaseOutcome Sweep::recordProcess(size_t c, ExitStatus code, int signal) {
    const std::string d = caseDir(c);
    const std::string text =
        fs::exists(d + "/metrics.json") ? recordText(d + "/metrics.json") : std::string();
    if (signal) {  // a killed process says nothing itself: its log says what ended it
        std::ofstream log(d + "/log.txt", std::ios::app);
        log << "sweep: the case's process was ended by " << signalName(signal) << " (signal " << signal
            << ")\n";
    }
    CaseOutcome o = record(c, code, signal, text);
    std::error_code ec;
    if (m_out.save == SaveMode::Summary) {
        fs::remove_all(d, ec);
    } else if (m_out.save == SaveMode::Metrics) {
        fs::remove(d + "/timeseries.csv", ec);
        fs::remove(d + "/standard/timeseries.csv", ec);
    }
    return o;
}

void Sweep::discardUnfinished(size_t c) const {
    if (!writesCaseDirs()) return;
    std::error_code ec;
    fs::remove(caseDir(c) + "/metrics.json", ec);
}

/// Records a finished case from its exit status, the signal that ended its
/// process (0: it exited) and the metrics text it left ("" when none: bad
/// input, a crash); returns what is kept as its metrics.json. Writes a
/// failure's metrics.json, then sweep.json (last: it marks the case
/// finished), when the sweep keeps the case's files. A case without metrics
/// whose process a signal ended is "crashed", with the signal's number
/// (results.csv's `signal` column) and name.
CaseOutcome Sweep::record(size_t c, ExitStatus code, int signal, const std::string& text) {
    bool ok = false;
    CaseRecord r = recordOf(text, code, &ok);
    std::string kept = text;
    if (!ok) {
        const RunStatus status = code == kExitBadInput ? RunStatus::BadInput
                                 : signal              ? RunStatus::Crashed
                                                       : RunStatus::Error;
        JsonObject failure;
        failure.set("status", statusName(status)).set("sweep_exit_code", int(code));
        if (signal) failure.set("signal", signal).set("signal_name", signalName(signal));
        kept = failure.str() + "\n";  // as JsonObject::write writes it
        r = recordOf(kept, code);
    }
    if (keepsCaseFiles()) {
        const std::string d = caseDir(c);
        if (!ok) writeFileAtomically(d + "/metrics.json", kept);
        // The exit code is kept next to the metrics (resumed sweeps read it back).
        sweepRecord(code, ok ? 0 : signal).write(d + "/sweep.json");
    }
    m_records[c] = std::move(r);  // each case's own slot: no lock
    CaseOutcome o;
    o.exitCode = code;
    o.status = statusText(c);
    o.metricsText = std::move(kept);
    return o;
}

void Sweep::recordReport(size_t c, ExitStatus code, const std::string& metricsText) {
    CaseRecord r = recordOf(metricsText, code);
    const std::string d = caseDir(c);
    if (keepsCaseFiles() && !fs::exists(d + "/metrics.json")) {  // another machine's file system
        fs::create_directories(d);
        writeFileAtomically(d + "/case.ini", caseIni(c));
        writeFileAtomically(d + "/metrics.json", metricsText);
        sweepRecord(code, r.signal).write(d + "/sweep.json");
    }
    m_records[c] = std::move(r);
}

std::string Sweep::statusText(size_t c) const {
    const CaseRecord& r = m_records[c];
    return r.signal ? std::string(statusName(r.status)) + " (" + signalName(r.signal) + ")"
                    : statusName(r.status);
}

std::map<std::string, int> Sweep::statusCounts() const {
    std::map<std::string, int> counts;
    for (const auto& r : m_records) ++counts[statusName(r.status)];
    return counts;
}

std::vector<MatColumn> Sweep::resultColumns(const std::set<std::string>& metricNames) const {
    // Each column's text as results.csv has it (`text`, else the number's)
    // and, unless it is a text column of results.mat, its numbers (NaN: none;
    // a metric is never NaN, flattenNumeric keeps finite numbers only).
    std::vector<MatColumn> columns;
    const auto add = [&](const std::string& name, const std::function<std::string(size_t)>& text,
                         const std::function<double(size_t)>& number = {}) {
        MatColumn col{name, !number, {}, {}};
        for (size_t c = 0; c < m_records.size(); ++c) {
            const double x = number ? number(c) : NAN;
            col.text.push_back(text ? text(c) : std::isnan(x) ? std::string() : formatTable(x));
            if (number) col.numbers.push_back(x);
        }
        columns.push_back(std::move(col));
    };
    add("case", [this](size_t c) { return caseId(c); });
    for (size_t a = 0; a < m_study.axes.size(); ++a) {
        const auto text = [&](size_t c) { return m_study.cases[c][a]; };
        if (isNumericAxis(m_study, a))
            add(m_study.axes[a].key, text, [&](size_t c) { return *readReal(m_study.cases[c][a]); });
        else
            add(m_study.axes[a].key, text);
    }
    add("status", [this](size_t c) { return std::string(statusName(m_records[c].status)); });
    add(
        "exit_code", [this](size_t c) { return std::to_string(int(m_records[c].exitCode)); },
        [this](size_t c) { return double(int(m_records[c].exitCode)); });
    for (const auto& n : metricNames)
        add(n, {}, [&](size_t c) {
            const auto it = m_records[c].metrics.find(n);
            return it != m_records[c].metrics.end() ? it->second : NAN;
        });
    return columns;
}

void Sweep::writeTables(const std::string& title) const {
    if (m_out.dir.empty()) return;
    // Columns: every numeric metric of any case, sorted by name.
    std::set<std::string> names;
    for (const auto& r : m_records)
        for (const auto& [k, v] : r.metrics) names.insert(k);
    const std::vector<MatColumn> columns = resultColumns(names);
    std::ostringstream csv;
    for (size_t c = 0; c <= m_records.size(); ++c) {  // the header, then a row per case
        for (size_t i = 0; i < columns.size(); ++i)
            csv << (i ? "," : "") << csvField(c == 0 ? columns[i].name : columns[i].text[c - 1]);
        csv << "\n";
    }
    writeFileAtomically(m_out.dir + "/results.csv", csv.str());
    if (m_out.mat) writeTableMat(m_out.dir + "/" + kMatFileName, columns);

    // Main metrics present in this sweep.
    const std::vector<std::string> candidates{"max_midspan_deflection_m_max",
                                              "max_carbody_acceleration_m_s2",
                                              "max_train_carbody_acceleration_m_s2",
                                              "wheelset_nrms_error_percent",
                                              "wheelset_peak_error_percent",
                                              "J1_delay_ms",
                                              "J2_nrms_percent",
                                              "J3_peak_percent"};
    std::vector<std::string> main;
    for (const auto& n : candidates)
        if (names.count(n)) main.push_back(n);
    // A coupling run's point is how far the driven table moves the others:
    // each other table's peak ratio (metrics.json `coupling.tables`).
    for (const auto& n : names)
        if (n.rfind("coupling.tables_", 0) == 0 && n.size() > 11 &&
            n.compare(n.size() - 11, 11, ".peak_ratio") == 0)
            main.push_back(n);

    std::ostringstream md;
    md << "# Sweep " << title << "\n\n"
       << m_records.size() << " cases of `vrths " << commandName(m_study.command) << "` (" << m_study.mode
       << (m_study.mode == "random" ? ", seed " + std::to_string(m_study.seed) : std::string()) << "):";
    for (const auto& [s, n] : statusCounts()) md << " " << n << " " << s << ";";
    md << " full table in results.csv.\n\n";
    auto header = [&md](const std::vector<std::string>& cols) {
        md << "|";
        for (const auto& c : cols) md << " " << c << " |";
        md << "\n|";
        for (size_t i = 0; i < cols.size(); ++i) md << "---|";
        md << "\n";
    };
    std::vector<std::string> cols{"case"};
    for (const auto& a : m_study.axes) cols.push_back(a.key);
    cols.push_back("status");
    cols.insert(cols.end(), main.begin(), main.end());
    header(cols);
    for (size_t c = 0; c < m_records.size(); ++c) {
        const auto& r = m_records[c];
        md << "| " << caseId(c) << " |";
        for (const auto& v : m_study.cases[c]) md << " " << v << " |";
        md << " " << statusText(c) << " |";
        for (const auto& n : main) {
            const auto it = r.metrics.find(n);
            md << " " << (it != r.metrics.end() ? formatTable(it->second) : std::string("–")) << " |";
        }
        md << "\n";
    }
    // Per numeric axis: min/median/max of the main metrics per axis value.
    for (size_t a = 0; a < m_study.axes.size(); ++a) {
        const auto& axis = m_study.axes[a];
        if (main.empty() || !isNumericAxis(m_study, a)) continue;
        std::map<double, std::vector<size_t>> byValue;
        for (size_t c = 0; c < m_study.cases.size(); ++c)
            byValue[*readReal(m_study.cases[c][a])].push_back(c);
        md << "\n## By " << axis.key << " (min / median / max over the other axes)\n\n";
        std::vector<std::string> h{axis.key, "cases"};
        h.insert(h.end(), main.begin(), main.end());
        header(h);
        for (const auto& [value, cs] : byValue) {
            md << "| " << formatTable(value) << " | " << cs.size() << " |";
            for (const auto& n : main) {
                std::vector<double> v;
                for (size_t c : cs) {
                    const auto it = m_records[c].metrics.find(n);
                    if (it != m_records[c].metrics.end() && std::isfinite(it->second))
                        v.push_back(it->second);
                }
                char buf[128] = "–";
                if (!v.empty())
                    std::snprintf(buf, sizeof buf, "%.4g / %.4g / %.4g",
                                  *std::min_element(v.begin(), v.end()), median(v),
                                  *std::max_element(v.begin(), v.end()));
                md << " " << buf << " |";
            }
            md << "\n";
        }
    }
    writeFileAtomically(m_out.dir + "/summary.md", md.str());
}

void runSweepCases(Sweep& sweep, const std::vector<size_t>& which, int workers,
                   const std::function<void(size_t, CaseOutcome&, size_t)>& onDone, const CaseRunner& run) {
    std::mutex mutex;  // running, onDone
    size_t running = 0;
    parallelFor(which.size(), workers, [&](size_t j) {
        const size_t c = which[j];
        {
            std::lock_guard<std::mutex> lock(mutex);
            ++running;
        }
        CaseOutcome o;
        try {
            sweep.prepareCase(c);
            o = run ? run(c) : sweep.runInProcess(c);  // a case's own errors are its record
        } catch (...) {                                // the sweep's own files: stop
            std::lock_guard<std::mutex> lock(mutex);
            --running;
            throw;
        }
        std::lock_guard<std::mutex> lock(mutex);
        --running;
        if (onDone) onDone(c, o, running);
        return !o.interrupted;
    });
}

// --- the records read back ---------------------------------------------------------

std::map<std::string, double> flattenMetrics(const std::string& json, std::string* status) {
    const nlohmann::ordered_json metrics = parseJson(json, "metrics.json");
    if (!metrics.is_object()) throw std::runtime_error("metrics.json: expected an object");
    return flattenNumeric(metrics, status);
}

int recordedExitCode(const std::map<std::string, double>& metrics, const std::string& key) {
    const auto it = metrics.find(key);
    return it == metrics.end() ? kExitOk : exitStatusOf(it->second);
}

}  // namespace vrths
