#include "Sweep.h"

#include "RunSupport.h"
#include "Runs.h"
#include "apps/runs/Batch.h"
#include "bridge/BridgeParams.h"
#include "bridge/VbiParams.h"
#include "controllers/Controller.h"
#include "controllers/loop/Interrupt.h"
#include "models/Json.h"
#include "models/Process.h"
#include "models/Text.h"
#include "models/TimeSeries.h"

#ifdef VRTHS_HAVE_MPI
#include <mpi.h>
#endif

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace fs = std::filesystem;

namespace vrths {

namespace {

std::string formatNumber(double v) { return formatValue(v); }

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// PATH.part, synced and renamed: readers never see a half-written file, and
/// a write that fails (a full disk) is an error naming the file (exit 1).
void writeFile(const std::string& path, const std::string& text) { writeFileAtomically(path, text); }

}  // namespace

// --- running cases ------------------------------------------------------------

namespace {

struct CaseResult {
    bool done = false;
    std::string status;
    int exitCode = 0;
    int signal = 0;  ///< the signal that ended a crashed case's process
    std::map<std::string, double> metrics;
};

/// sweep.save: what the sweep keeps of each case.
enum class SaveMode { Summary, Metrics, All };

SaveMode saveModeOf(const std::string& name) {
    return name == "summary" ? SaveMode::Summary : name == "all" ? SaveMode::All : SaveMode::Metrics;
}

/// What running a case left: its exit status and the text recorded as its
/// metrics.json (the run's own, or the sweep's record of a failure). An
/// interrupted case left nothing to record: it runs again on a resume.
struct CaseOutcome {
    bool interrupted = false;
    int exitCode = 0;
    std::string status;
    std::string metricsText;
};

class SweepRunner {
public:
    /// base: the configuration every case starts from (defaults, --config FILE).
    SweepRunner(const Study& study, const CommandLine& cl, std::string dir, SaveMode save, Config base)
        : m_study(study),
          m_cl(cl),
          m_dir(std::move(dir)),
          m_save(save),
          m_base(std::move(base)),
          m_command(study.command == "chirp" ? CaseCommand::Chirp : CaseCommand::Vbi),
          m_header(pluginHeader(cl)) {
        char buf[4096];
        const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
        if (n <= 0) throw std::runtime_error("cannot find the vrths binary (/proc/self/exe)");
        m_exe.assign(buf, size_t(n));
        m_width =
            std::max<size_t>(4, std::to_string(study.cases.empty() ? 0 : study.cases.size() - 1).size());
        m_results.resize(study.cases.size());
    }

    size_t numCases() const { return m_study.cases.size(); }
    std::string caseId(size_t c) const {
        std::string s = std::to_string(c);
        return std::string(m_width > s.size() ? m_width - s.size() : 0, '0') + s;
    }
    std::string caseDir(size_t c) const { return m_dir + "/cases/" + caseId(c); }

    /// The case's parameters as an INI text (compared on a restart).
    std::string caseIni(size_t c) const {
        std::string s = "# vrths sweep case " + caseId(c) + "\ncommand = " + m_study.command + "\n";
        if (m_study.compareStandard) s += "compare_standard = on\n";
        for (const auto& [k, v] : m_study.base)
            if (k != "sweep.save") s += k + " = " + v + "\n";  // what is kept does not change the case
        for (size_t a = 0; a < m_study.axes.size(); ++a)
            s += m_study.axes[a].key + " = " + m_study.cases[c][a] + "\n";
        return s;
    }

    std::vector<std::string> caseArgs(size_t c) const {
        std::vector<std::string> args{m_exe, m_study.command};
        for (const auto& p : m_cl.plugins) args.insert(args.end(), {"--plugin", p});
        if (!m_cl.configFile.empty()) args.insert(args.end(), {"--config", m_cl.configFile});
        for (const auto& [k, v] : m_study.base) args.insert(args.end(), {"--" + k, v});
        for (size_t a = 0; a < m_study.axes.size(); ++a)
            args.insert(args.end(), {"--" + m_study.axes[a].key, m_study.cases[c][a]});
        if (m_study.compareStandard) args.push_back("--compare-standard");
        args.insert(args.end(), {"--out", caseDir(c)});
        return args;
    }

    /// Loads a finished case from its directory; false when it must run.
    bool loadFinished(size_t c) {
        if (m_save == SaveMode::Summary) return false;  // nothing of a case was kept
        const std::string d = caseDir(c);
        // sweep.json is written last: a case killed (or its sweep) before it is not finished.
        if (!fs::exists(d + "/metrics.json") || !fs::exists(d + "/sweep.json") ||
            slurp(d + "/case.ini") != caseIni(c))
            return false;
        CaseResult r;
        try {
            r.metrics = flattenMetrics(slurp(d + "/metrics.json"), &r.status);
            const auto record = flattenMetrics(slurp(d + "/sweep.json"));
            if (!record.count("exit_code")) return false;
            r.exitCode = recordedExitCode(record, "exit_code");
            if (record.count("signal")) r.signal = recordedExitCode(record, "signal");
        } catch (const std::exception&) {
            return false;  // half-written: run again
        }
        if (r.status.empty() || r.status == "interrupted") return false;
        // With sweep.save = all a case that ran (not one rejected before) keeps its time series.
        const bool ran = r.status != "bad-input" && r.status != "error" && r.status != "crashed";
        if (m_save == SaveMode::All && ran && !fs::exists(d + "/timeseries.csv")) return false;
        r.metrics.erase("sweep_exit_code");
        r.done = true;
        m_results[c] = r;
        return true;
    }

    /// Prepares a case directory: empties a stale one, writes case.ini.
    void prepareCase(size_t c) const {
        if (!writesCaseDirs()) return;
        const std::string d = caseDir(c);
        std::error_code ec;
        fs::remove_all(d, ec);
        fs::create_directories(d);
        writeFile(d + "/case.ini", caseIni(c));
    }

    /// Starts the case's child process (stdout/stderr to log.txt).
    pid_t spawn(size_t c) const {
        ProcessOptions options;
        options.logFile = caseDir(c) + "/log.txt";
        options.dieWithParent = true;  // dies with the sweep
        // A child never initializes MPI: hide the launcher's environment.
        options.unsetEnv = {"OMPI_COMM_WORLD_SIZE"};
        return startProcess(caseArgs(c), options);
    }

    /// A case directory exists while the case runs: the sweep keeps the
    /// case's files, or its child process writes them.
    bool writesCaseDirs() const { return m_save != SaveMode::Summary || m_cl.isolate; }

    /// An MPI worker rank's preparation of a case rank 0 prepared already
    /// (again when the ranks do not share a file system).
    void prepareOnWorker(size_t c) const {
        if (!writesCaseDirs()) return;
        fs::create_directories(caseDir(c));
        if (!fs::exists(caseDir(c) + "/case.ini")) prepareCase(c);
    }

    /// Runs case c in this process or (--isolate) as a child process; may
    /// be called from several threads at once for different cases.
    CaseOutcome runCase(size_t c) { return m_cl.isolate ? runIsolated(c) : runInProcess(c); }

    /// Runs case c through the run API: the configuration and the exit
    /// status its `vrths COMMAND` child would have had, recorded the same way.
    CaseOutcome runInProcess(size_t c) {
        const std::string d = caseDir(c);
        const bool keep = m_save != SaveMode::Summary;
        std::string text, log;
        int code = kExitOk;
        try {
            Config cfg = m_base;
            for (const auto& [k, v] : m_study.base) cfg.set(k, v);
            for (size_t a = 0; a < m_study.axes.size(); ++a)
                cfg.set(m_study.axes[a].key, m_study.cases[c][a]);
            const Case run(m_command, cfg, m_study.compareStandard);
            for (const auto& w : run.warnings()) log += "vrths: warning: " + w + "\n";
            RunOutput out;
            if (keep) {
                out.dir = d;
                out.configHeader = m_header;
                out.timeseries = m_save == SaveMode::All;
            }
            const RunResult r = run.run(out);  // no progress callback: the sweep prints per case
            if (r.status == "interrupted") {
                std::error_code ec;
                fs::remove(d + "/metrics.json", ec);  // the case did not finish
                CaseOutcome o;
                o.interrupted = true;
                return o;
            }
            // Flattened from the JSON text, as a child's metrics.json is: the same digits.
            text = r.metrics.str();
            // What `vrths chirp|vbi` returns: the run's own stop first, then the comparison's.
            code = exitStatusFor(r.run.stats.status != "ok" ? r.run.stats.status : r.status);
        } catch (const ConfigError& e) {
            code = kExitBadInput;
            log += std::string("vrths: ") + e.what() + "\n";
        } catch (const std::exception& e) {
            code = kExitError;
            log += std::string("vrths: error: ") + e.what() + "\n";
        }
        if (keep && !log.empty()) writeFile(d + "/log.txt", log);
        CaseOutcome o;
        o.exitCode = code;
        o.metricsText = record(c, code, 0, text);
        o.status = statusText(c);
        return o;
    }

    /// Runs case c as a child process and waits for it (a pool thread).
    CaseOutcome runIsolated(size_t c) {
        const pid_t pid = spawn(c);
        {
            std::lock_guard<std::mutex> lock(m_childMutex);
            m_children.insert(pid);
        }
        const ProcessExit child = waitProcess(pid);
        {
            std::lock_guard<std::mutex> lock(m_childMutex);
            m_children.erase(pid);
        }
        if (interruptSignal()) {
            std::error_code ec;
            fs::remove(caseDir(c) + "/metrics.json", ec);
            CaseOutcome o;
            o.interrupted = true;
            return o;
        }
        return finish(c, child);
    }

    /// Sends SIGTERM to the running children (the sweep was interrupted).
    void stopChildren() {
        std::lock_guard<std::mutex> lock(m_childMutex);
        for (pid_t p : m_children) ::kill(p, SIGTERM);
    }

    /// Records a finished child: its metrics.json, or (no metrics: bad input,
    /// crash) the record the sweep writes with the status it infers.
    CaseOutcome finish(size_t c, const ProcessExit& child) {
        const std::string d = caseDir(c);
        const int code = child.status();
        const std::string text = fs::exists(d + "/metrics.json") ? slurp(d + "/metrics.json") : std::string();
        if (child.signal) {  // a killed process says nothing itself: its log says what ended it
            std::ofstream log(d + "/log.txt", std::ios::app);
            log << "sweep: the case's process was ended by " << signalName(child.signal) << " (signal "
                << child.signal << ")\n";
        }
        CaseOutcome o;
        o.exitCode = code;
        o.metricsText = record(c, code, child.signal, text);
        o.status = statusText(c);
        std::error_code ec;
        if (m_save == SaveMode::Summary) {
            fs::remove_all(d, ec);
        } else if (m_save == SaveMode::Metrics) {
            fs::remove(d + "/timeseries.csv", ec);
            fs::remove(d + "/standard/timeseries.csv", ec);
        }
        return o;
    }

    /// Records a finished case from its exit status, the signal that ended
    /// its process (0: it exited) and the metrics text it left ("" when none:
    /// bad input, a crash); returns the text kept as its metrics.json. Writes
    /// a failure's metrics.json, then sweep.json (last: it marks the case
    /// finished), unless the sweep keeps nothing per case. A case without
    /// metrics whose process a signal ended is "crashed", with the signal's
    /// number (results.csv's `signal` column) and name.
    std::string record(size_t c, int code, int signal, const std::string& text) {
        CaseResult r;
        r.exitCode = code;
        bool ok = false;
        try {
            if (!text.empty()) {
                r.metrics = flattenMetrics(text, &r.status);
                ok = !r.status.empty();
            }
        } catch (const std::exception&) {
        }
        std::string signalFields;
        if (!ok) {
            r.metrics.clear();
            r.status = code == kExitBadInput ? "bad-input" : signal ? "crashed" : "error";
            if (signal) {
                r.signal = signal;
                r.metrics["signal"] = signal;
                signalFields = ", \"signal\": " + std::to_string(signal) + ", \"signal_name\": \"" +
                               signalName(signal) + "\"";
            }
        }
        const std::string kept = ok ? text
                                    : "{\"status\": \"" + r.status +
                                          "\", \"sweep_exit_code\": " + std::to_string(code) + signalFields +
                                          "}\n";
        if (m_save != SaveMode::Summary) {
            const std::string d = caseDir(c);
            if (!ok) writeFile(d + "/metrics.json", kept);
            // The exit code is kept next to the metrics (resumed sweeps read it back).
            writeFile(d + "/sweep.json", "{\"exit_code\": " + std::to_string(code) + signalFields + "}\n");
        }
        r.done = true;
        m_results[c] = std::move(r);  // each case's own slot: no lock
        return kept;
    }

    /// Stores a result sent by an MPI worker (the metrics.json text).
    void store(size_t c, int code, const std::string& metricsText) {
        const std::string d = caseDir(c);
        if (m_save != SaveMode::Summary &&
            !fs::exists(d + "/metrics.json")) {  // another machine's file system
            fs::create_directories(d);
            writeFile(d + "/case.ini", caseIni(c));
            writeFile(d + "/metrics.json", metricsText);
            writeFile(d + "/sweep.json", "{\"exit_code\": " + std::to_string(code) + "}\n");
        }
        CaseResult r;
        r.exitCode = code;
        try {
            r.metrics = flattenMetrics(metricsText, &r.status);
        } catch (const std::exception&) {
            r.status = "error";
        }
        if (r.metrics.count("signal") && r.status == "crashed")
            r.signal = recordedExitCode(r.metrics, "signal");
        r.metrics.erase("sweep_exit_code");
        r.done = true;
        m_results[c] = r;
    }

    /// A case's status as the progress lines and summary.md show it:
    /// "crashed (SIGSEGV)" for a crash, else the status.
    std::string statusText(size_t c) const {
        const CaseResult& r = m_results[c];
        if (!r.done) return "not-run";
        return r.signal ? r.status + " (" + signalName(r.signal) + ")" : r.status;
    }

    void writeTables(const std::string& studyPath) const;

    const Study& study() const { return m_study; }
    const std::string& dir() const { return m_dir; }
    SaveMode save() const { return m_save; }
    const std::vector<CaseResult>& results() const { return m_results; }

private:
    const Study& m_study;
    const CommandLine& m_cl;
    std::string m_dir;
    std::string m_exe;
    size_t m_width = 4;
    std::vector<CaseResult> m_results;
    SaveMode m_save;
    Config m_base;
    CaseCommand m_command;
    std::string m_header;  // config.ini's head: the plug-ins
    std::mutex m_childMutex;
    std::set<pid_t> m_children;  // isolated cases running on pool threads
};

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string r = "\"";
    for (char ch : s) r += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return r + "\"";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void SweepRunner::writeTables(const std::string& studyPath) const {
    // Columns: every numeric metric of any case, sorted by name.
    std::set<std::string> names;
    for (const auto& r : m_results)
        for (const auto& [k, v] : r.metrics) names.insert(k);
    std::ostringstream csv;
    csv << "case";
    for (const auto& a : m_study.axes) csv << "," << csvField(a.key);
    csv << ",status,exit_code";
    for (const auto& n : names) csv << "," << csvField(n);
    csv << "\n";
    for (size_t c = 0; c < m_results.size(); ++c) {
        const auto& r = m_results[c];
        csv << caseId(c);
        for (const auto& v : m_study.cases[c]) csv << "," << csvField(v);
        csv << "," << (r.done ? r.status : "not-run") << "," << r.exitCode;
        for (const auto& n : names) {
            csv << ",";
            const auto it = r.metrics.find(n);
            if (it != r.metrics.end()) csv << formatNumber(it->second);
        }
        csv << "\n";
    }
    writeFile(m_dir + "/results.csv", csv.str());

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
    std::map<std::string, int> counts;
    for (const auto& r : m_results) ++counts[r.done ? r.status : "not-run"];

    std::ostringstream md;
    md << "# Sweep " << studyPath << "\n\n"
       << m_results.size() << " cases of `vrths " << m_study.command << "` (" << m_study.mode
       << (m_study.mode == "random" ? ", seed " + std::to_string(m_study.seed) : std::string()) << "):";
    for (const auto& [s, n] : counts) md << " " << n << " " << s << ";";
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
    for (size_t c = 0; c < m_results.size(); ++c) {
        const auto& r = m_results[c];
        md << "| " << caseId(c) << " |";
        for (const auto& v : m_study.cases[c]) md << " " << v << " |";
        md << " " << statusText(c) << " |";
        for (const auto& n : main) {
            const auto it = r.metrics.find(n);
            md << " " << (it != r.metrics.end() ? formatNumber(it->second) : std::string("–")) << " |";
        }
        md << "\n";
    }
    // Per numeric axis: min/median/max of the main metrics per axis value.
    for (size_t a = 0; a < m_study.axes.size(); ++a) {
        const auto& axis = m_study.axes[a];
        bool numeric = true;
        for (size_t c = 0; c < m_study.cases.size() && numeric; ++c) {
            char* end = nullptr;
            std::strtod(m_study.cases[c][a].c_str(), &end);
            numeric = end && *end == '\0';
        }
        if (!numeric || main.empty()) continue;
        std::map<double, std::vector<size_t>> byValue;
        for (size_t c = 0; c < m_study.cases.size(); ++c)
            byValue[std::strtod(m_study.cases[c][a].c_str(), nullptr)].push_back(c);
        md << "\n## By " << axis.key << " (min / median / max over the other axes)\n\n";
        std::vector<std::string> h{axis.key, "cases"};
        h.insert(h.end(), main.begin(), main.end());
        header(h);
        for (const auto& [value, cs] : byValue) {
            md << "| " << formatNumber(value) << " | " << cs.size() << " |";
            for (const auto& n : main) {
                std::vector<double> v;
                for (size_t c : cs) {
                    const auto it = m_results[c].metrics.find(n);
                    if (it != m_results[c].metrics.end() && std::isfinite(it->second))
                        v.push_back(it->second);
                }
                char buf[128];
                if (v.empty())
                    std::snprintf(buf, sizeof buf, "–");
                else
                    std::snprintf(buf, sizeof buf, "%.4g / %.4g / %.4g",
                                  *std::min_element(v.begin(), v.end()), median(v),
                                  *std::max_element(v.begin(), v.end()));
                md << " " << buf << " |";
            }
            md << "\n";
        }
    }
    writeFile(m_dir + "/summary.md", md.str());
}

// Children of a local sweep, killed when the sweep is interrupted.
std::vector<pid_t> g_children;
volatile sig_atomic_t g_interrupted = 0;

void onSignal(int sig) {
    g_interrupted = sig;
    for (pid_t p : g_children)
        if (p > 0) ::kill(p, SIGTERM);
}

class Clock {
public:
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    }

private:
    std::chrono::steady_clock::time_point m_start = std::chrono::steady_clock::now();
};

/// Ends an interrupted sweep: says how far it got and ends by the signal
/// (a shell reports 128 + its number), writing no table.
[[noreturn]] void endByInterrupt(int sig, size_t done, size_t total, bool resumable) {
    std::fprintf(stderr, "sweep: interrupted; %zu/%zu cases finished (%s)\n", done, total,
                 resumable
                     ? "start it again to resume"
                     : "sweep.save = summary keeps nothing of a case: started again it runs every case");
    std::fflush(stderr);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    std::_Exit(128 + sig);
}

/// Runs the pending cases in this process, on `workers` threads.
void runThreads(SweepRunner& runner, const std::vector<size_t>& pending, int workers, size_t alreadyDone) {
    installInterruptHandlers();
    const Clock clock;
    std::mutex mutex;  // the counters and the progress lines
    size_t done = alreadyDone, running = 0;
    const size_t total = runner.numCases();
    parallelFor(pending.size(), workers, [&](size_t j) {
        const size_t c = pending[j];
        {
            std::lock_guard<std::mutex> lock(mutex);
            ++running;
        }
        CaseOutcome o;
        try {
            runner.prepareCase(c);
            o = runner.runInProcess(c);  // a case's own errors are its record
        } catch (...) {                  // the sweep's own files: stop
            std::lock_guard<std::mutex> lock(mutex);
            --running;
            throw;
        }
        std::lock_guard<std::mutex> lock(mutex);
        --running;
        if (o.interrupted) return false;
        ++done;
        std::fprintf(stderr, "sweep: case %s %s (%zu/%zu done, %zu running, %.1f s)\n",
                     runner.caseId(c).c_str(), o.status.c_str(), done, total, running, clock.seconds());
        return true;
    });
    if (const int sig = interruptSignal())
        endByInterrupt(sig, done, total, runner.save() != SaveMode::Summary);
}

/// Runs the pending cases locally as child processes, `workers` at a time.
void runLocal(SweepRunner& runner, const std::vector<size_t>& pending, int workers, size_t alreadyDone) {
    g_children.assign(size_t(workers), 0);
    std::vector<size_t> slotCase(size_t(workers), 0);
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    const Clock clock;
    size_t next = 0, running = 0, done = alreadyDone;
    const size_t total = runner.numCases();
    while ((next < pending.size() || running > 0) && !g_interrupted) {
        while (next < pending.size() && running < size_t(workers)) {
            const size_t slot =
                size_t(std::find(g_children.begin(), g_children.end(), 0) - g_children.begin());
            const size_t c = pending[next++];
            runner.prepareCase(c);
            slotCase[slot] = c;
            g_children[slot] = runner.spawn(c);
            ++running;
        }
        const ProcessExit child = waitProcess(-1);
        if (child.pid < 0) break;
        const auto it = std::find(g_children.begin(), g_children.end(), child.pid);
        if (it == g_children.end()) continue;
        const size_t slot = size_t(it - g_children.begin());
        *it = 0;
        --running;
        if (g_interrupted) break;
        const std::string status = runner.finish(slotCase[slot], child).status;
        ++done;
        std::fprintf(stderr, "sweep: case %s %s (%zu/%zu done, %zu running, %.1f s)\n",
                     runner.caseId(slotCase[slot]).c_str(), status.c_str(), done, total, running,
                     clock.seconds());
    }
    if (g_interrupted) {
        for (size_t slot = 0; slot < g_children.size(); ++slot) {
            if (g_children[slot] <= 0) continue;
            waitProcess(g_children[slot]);
            // A child stopped by the signal records its run as interrupted: not finished.
            std::error_code ec;
            fs::remove(runner.caseDir(slotCase[slot]) + "/metrics.json", ec);
        }
        std::fprintf(stderr, "sweep: interrupted; %zu/%zu cases finished (start it again to resume)\n", done,
                     total);
        signal(g_interrupted, SIG_DFL);
        ::raise(g_interrupted);
    }
}

#ifdef VRTHS_HAVE_MPI
constexpr int kTagRequest = 1, kTagMetrics = 2, kTagWork = 3;

/// Waits for a message without spinning: Open MPI's blocking receive polls
/// and would take a whole core from the cases (rank 0 mostly waits). False
/// when a stop was requested first.
bool awaitMessage(int source, int tag, MPI_Status& st) {
    for (int flag = 0;;) {
        MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
        if (flag) return true;
        if (interruptSignal()) return false;
        ::usleep(500);
    }
}

// A worker rank's message to rank 0 (tag kTagRequest): {case id or -1, its
// exit status, 1 to be sent a case id (-1: none left) or 0}, followed for a
// case by its metrics text (kTagMetrics). {-1, 0, 0} ends the rank.

/// Rank 0: hands out the pending case ids on request (dynamic load
/// balancing), collects each case's exit code and metrics text.
void mpiMaster(SweepRunner& runner, const std::vector<size_t>& pending, int ranks, size_t alreadyDone) {
    installInterruptHandlers();
    const Clock clock;
    size_t next = 0, done = alreadyDone;
    int active = ranks - 1;
    const auto stop = [&] {
        endByInterrupt(interruptSignal(), done, runner.numCases(), runner.save() != SaveMode::Summary);
    };
    while (active > 0) {
        long msg[3];
        MPI_Status st;
        if (!awaitMessage(MPI_ANY_SOURCE, kTagRequest, st)) stop();
        const int worker = st.MPI_SOURCE;
        MPI_Recv(msg, 3, MPI_LONG, worker, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (msg[0] >= 0) {
            int len = 0;
            MPI_Status ms;
            if (!awaitMessage(worker, kTagMetrics, ms)) stop();
            MPI_Get_count(&ms, MPI_CHAR, &len);
            std::string text(size_t(len), '\0');
            MPI_Recv(text.data(), len, MPI_CHAR, worker, kTagMetrics, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            const size_t c = size_t(msg[0]);
            runner.store(c, int(msg[1]), text);
            ++done;
            std::fprintf(stderr, "sweep: case %s %s on rank %d (%zu/%zu done, %.1f s)\n",
                         runner.caseId(c).c_str(), runner.statusText(c).c_str(), worker, done,
                         runner.numCases(), clock.seconds());
        }
        if (msg[2]) {
            long work = -1;
            if (next < pending.size()) {
                work = long(pending[next++]);
                runner.prepareCase(size_t(work));
            }
            MPI_Send(&work, 1, MPI_LONG, worker, kTagWork, MPI_COMM_WORLD);
        } else if (msg[0] < 0) {
            --active;
        }
    }
    if (interruptSignal()) stop();
}

/// Ranks >= 1: keeps up to `workers` cases running on a pool of threads,
/// asking rank 0 for a case whenever one finishes; only this thread calls MPI.
void mpiWorker(SweepRunner& runner, int workers) {
    installInterruptHandlers();
    std::mutex mutex;  // todo, finished, closing, failure
    std::condition_variable changed;
    std::deque<size_t> todo;
    std::deque<std::pair<size_t, CaseOutcome>> finished;
    bool closing = false;
    std::exception_ptr failure;
    const auto work = [&] {
        for (;;) {
            size_t c = 0;
            {
                std::unique_lock<std::mutex> lock(mutex);
                changed.wait(lock, [&] { return !todo.empty() || closing; });
                if (todo.empty()) return;
                c = todo.front();
                todo.pop_front();
            }
            CaseOutcome o;
            try {
                runner.prepareOnWorker(c);
                o = runner.runCase(c);
            } catch (...) {  // the sweep's own files: the rank stops
                std::lock_guard<std::mutex> lock(mutex);
                if (!failure) failure = std::current_exception();
                o.interrupted = true;
            }
            std::lock_guard<std::mutex> lock(mutex);
            finished.push_back({c, std::move(o)});
            changed.notify_all();
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < workers; ++i) pool.emplace_back(work);

    size_t inFlight = 0;
    bool exhausted = false;
    const auto stopping = [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return interruptSignal() || failure;
    };
    const auto send = [&](long c, int code, const std::string& text) {
        const bool want = !exhausted && !stopping();
        long msg[3] = {c, long(code), want ? 1L : 0L};
        MPI_Send(msg, 3, MPI_LONG, 0, kTagRequest, MPI_COMM_WORLD);
        if (c >= 0) MPI_Send(text.data(), int(text.size()), MPI_CHAR, 0, kTagMetrics, MPI_COMM_WORLD);
        if (!want) return;
        MPI_Status st;
        long id = -1;
        if (awaitMessage(0, kTagWork, st))
            MPI_Recv(&id, 1, MPI_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (id < 0) {
            exhausted = true;
            return;
        }
        std::lock_guard<std::mutex> lock(mutex);
        todo.push_back(size_t(id));
        ++inFlight;
        changed.notify_all();
    };
    const auto fill = [&] {
        while (!exhausted && inFlight < size_t(workers) && !stopping()) send(-1, 0, "");
    };
    fill();
    bool childrenStopped = false;
    while (inFlight > 0) {
        std::pair<size_t, CaseOutcome> f;
        {
            std::unique_lock<std::mutex> lock(mutex);
            while (finished.empty()) {
                changed.wait_for(lock, std::chrono::milliseconds(50));
                if (interruptSignal() && !childrenStopped) {  // isolated cases: their children stop too
                    runner.stopChildren();
                    childrenStopped = true;
                }
            }
            f = std::move(finished.front());
            finished.pop_front();
        }
        --inFlight;
        if (f.second.interrupted) continue;
        send(long(f.first), f.second.exitCode, f.second.metricsText);
        fill();
    }
    {
        std::lock_guard<std::mutex> lock(mutex);
        closing = true;
    }
    changed.notify_all();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    if (const int sig = interruptSignal()) {
        ::signal(sig, SIG_DFL);
        ::raise(sig);
        std::_Exit(128 + sig);
    }
    long bye[3] = {-1, 0, 0};
    MPI_Send(bye, 3, MPI_LONG, 0, kTagRequest, MPI_COMM_WORLD);
}
#endif

}  // namespace

int sweepCommand(const CommandLine& cl, int argc, char** argv) {
    if (cl.study.empty()) throw ConfigError("study", "", "vrths sweep needs --study FILE");
    const Study study = readStudy(cl.study);  // validates everything before any output
    const std::string dir = cl.out.empty() ? "runs/sweep" : cl.out;
    int workers = cl.workers > 0 ? cl.workers : availableWorkers();
    // Every case starts from the defaults and --config FILE; [base] and its
    // axis values go on top (as on a child's command line).
    Config base;
    if (!cl.configFile.empty()) applyConfigFile(cl.configFile, base);
    // sweep.save: the command line wins over [base], which wins over --config FILE.
    std::string save = base.getString("sweep.save");
    for (const auto& [k, v] : study.base)
        if (k == "sweep.save") save = v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--sweep.save" || a.rfind("--sweep.save=", 0) == 0) save = cl.config.getString("sweep.save");
    }

    int rank = 0, ranks = 1;
    bool mpi = false;
#ifdef VRTHS_HAVE_MPI
    // Only under mpirun, and only for the sweep command.
    if (std::getenv("OMPI_COMM_WORLD_SIZE") && std::atoi(std::getenv("OMPI_COMM_WORLD_SIZE")) > 1) {
        int provided = 0;  // a worker rank's pool threads never call MPI
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &ranks);
        mpi = true;
    }
#else
    (void)argc;
    (void)argv;
    if (std::getenv("OMPI_COMM_WORLD_SIZE") && std::atoi(std::getenv("OMPI_COMM_WORLD_SIZE")) > 1)
        throw std::runtime_error("this vrths was built without MPI: run the sweep without mpirun");
#endif

    SweepRunner runner(study, cl, dir, saveModeOf(save), base);
    int exitStatus = kExitOk;
    if (rank == 0) {
        std::error_code ec;
        fs::create_directories(runner.writesCaseDirs() ? dir + "/cases" : dir, ec);
        if (ec || !fs::is_directory(dir)) throw ConfigError("out", dir, "cannot create the directory");
        writeFile(dir + "/study.ini", slurp(cl.study));
        std::vector<size_t> pending;
        for (size_t c = 0; c < runner.numCases(); ++c) {
            if (!runner.loadFinished(c)) pending.push_back(c);
        }
        const size_t already = runner.numCases() - pending.size();
        std::fprintf(
            stderr, "sweep: %zu cases of vrths %s, %zu finished before, %zu to run on %s\n",
            runner.numCases(), study.command.c_str(), already, pending.size(),
            (mpi ? std::to_string(ranks - 1) + " MPI worker rank(s) x " + std::to_string(workers) +
                       (cl.isolate ? " isolated worker(s)" : " worker thread(s)")
                 : std::to_string(workers) + (cl.isolate ? " local isolated worker(s)" : " local worker(s)"))
                .c_str());
#ifdef VRTHS_HAVE_MPI
        if (mpi)
            mpiMaster(runner, pending, ranks, already);
        else
#endif
            if (cl.isolate)
            runLocal(runner, pending, workers, already);
        else
            runThreads(runner, pending, workers, already);
        runner.writeTables(cl.study);
        std::map<std::string, int> counts;
        for (const auto& r : runner.results()) ++counts[r.status];
        std::string line;
        for (const auto& [s, n] : counts) line += " " + std::to_string(n) + " " + s;
        std::printf("sweep: %zu cases:%s -> %s/results.csv, %s/summary.md\n", runner.numCases(), line.c_str(),
                    dir.c_str(), dir.c_str());
    }
#ifdef VRTHS_HAVE_MPI
    else {
        mpiWorker(runner, workers);
    }
    if (mpi) MPI_Finalize();
#endif
    return exitStatus;
}

}  // namespace vrths
