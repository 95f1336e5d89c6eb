#pragma once
// A sweep: the cases of a study (Study.h) run through the run API and
// recorded in one directory, one row per case in results.csv. The one
// implementation of a sweep's cases and records: `vrths sweep`
// (apps/cli/Sweep.h: options, printing, and the schedulers' process and MPI
// plumbing) and Python's vrths.sweep both stand on it, so the same study
// gives the same results.csv and summary.md either way.
//
// The study file, a case's configuration (the defaults, the base: `vrths
// sweep --config FILE` and the keys on its command line, or Python's base;
// then [base], then the case's axis and linked values: caseConfig), what
// sweep.save keeps, a case's directory DIR/cases/<id> and its records, the
// resume, results.csv, summary.md and results.mat: docs/SWEEPS.md. Every
// case's configuration is composed and checked when the Sweep is made,
// before anything is written (a ConfigError naming the case, exit 2); what
// only the run itself checks (Case, Run.h) makes the case "bad-input" when
// it runs. A case that throws or stops is recorded with its status and the
// sweep goes on.
//
// Threads: the methods that take a case (prepareCase, runInProcess,
// recordProcess, ...) may run at once on several threads for different
// cases; writeTables after they have ended.

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "MatFile.h"
#include "Run.h"
#include "Study.h"

namespace vrths {

/// sweep.save: what a sweep keeps of each case.
enum class SaveMode { Summary, Metrics, All };
/// The mode sweep.save's value names (summary | metrics | all).
SaveMode saveModeOf(const std::string& name);
/// sweep.save of a study run on `base`: [base]'s value when it sets one, else the base's.
SaveMode saveModeOf(const Study& study, const Config& base);
/// output.mat of [base], else of base: whether the sweep writes results.mat.
bool writesMatOf(const Study& study, const Config& base);

/// What a sweep knows of a case.
struct CaseRecord {
    RunStatus status = RunStatus::NotRun;   ///< NotRun until it has run (or was found finished)
    ExitStatus exitCode = kExitOk;          ///< what `vrths COMMAND` would have exited with
    int signal = 0;                         ///< the signal that ended a crashed case's process
    std::map<std::string, double> metrics;  ///< the numeric fields of its metrics.json (flattenMetrics)
};

/// What running a case left.
struct CaseOutcome {
    /// A stop request ended it: nothing is recorded, it runs again on a resume.
    bool interrupted = false;
    ExitStatus exitCode = kExitOk;
    std::string status;       ///< Sweep::statusText
    std::string metricsText;  ///< the text kept as its metrics.json (the run's, or the sweep's record)
    /// runInProcess: the run itself (its series in memory), or for a case that
    /// did not run a result with its status, message and record as metrics.
    std::optional<RunResult> run;
};

/// Where a sweep writes.
struct SweepOutput {
    std::string dir;                    ///< "" writes nothing (results in memory only)
    SaveMode save = SaveMode::Metrics;  ///< sweep.save
    std::string configHeader;           ///< comment lines before each case's config.ini (the plug-ins)
    bool childProcesses = false;        ///< each case's own process writes its directory (--isolate)
    bool mat = false;                   ///< output.mat: DIR/results.mat, the results table (MatFile.h)
};

class Sweep {
public:
    /// base: the defaults with --config FILE (or Python's base) applied;
    /// baseKeys: the keys set there (besides those off their defaults, which
    /// count as set too), under which a seismic case's defaults do not go.
    /// Composes and checks every case's configuration (ConfigError naming the
    /// case); writes nothing.
    Sweep(Study study, Config base, SweepOutput output, std::set<std::string> baseKeys = {});

    size_t numCases() const { return m_study.cases.size(); }
    const Study& study() const { return m_study; }
    const SweepOutput& output() const { return m_out; }
    /// The case's number, zero-padded to the width of the largest (at least 4).
    std::string caseId(size_t c) const;
    std::string caseDir(size_t c) const;
    /// The case's parameters as INI text: case.ini, compared on a resume.
    std::string caseIni(size_t c) const;
    /// The case's configuration: defaults, base, [base], its axis values.
    Config caseConfig(size_t c) const;
    /// Whether case directories are written (sweep.save above summary, or
    /// the cases' own processes write them).
    bool writesCaseDirs() const;

    /// An estimate of the bytes the sweep writes into DIR for the cases not
    /// finished there before (no sweep.json in their directory), each file
    /// rounded up to whole blocks of blockBytes: docs/SWEEPS.md, "Disk space"
    /// (it errs low, never refusing a sweep that fits). counted: the cases counted.
    double estimatedBytes(double blockBytes, size_t* counted = nullptr) const;

    /// Creates DIR (and DIR/cases when case directories are written) and
    /// copies the study file to DIR/study.ini (when studyFile is not "").
    /// ConfigError on key "out" when DIR cannot be made, or, before anything
    /// is written, when estimatedBytes exceeds the free space of DIR's file
    /// system (its nearest existing ancestor's).
    void createDirectory(const std::string& studyFile) const;
    /// The cases to run: those not finished before (the others loaded).
    std::vector<size_t> pendingCases();
    /// Empties a stale case directory and writes its case.ini.
    void prepareCase(size_t c) const;
    /// A worker's (MPI rank's) preparation of a case the master prepared
    /// already: again only when the ranks do not share a file system.
    void prepareOnWorker(size_t c) const;

    /// Runs case c in this process through the run API and records it: the
    /// exit status and record its `vrths COMMAND` process would have left.
    CaseOutcome runInProcess(size_t c);
    /// Records case c after its own process ended with `code` (`signal`: the
    /// signal that ended it, 0 if it exited), from the files it left.
    CaseOutcome recordProcess(size_t c, ExitStatus code, int signal);
    /// Removes what a case a stop request ended left as its metrics.json.
    void discardUnfinished(size_t c) const;
    /// Records case c from another process's report (an MPI worker rank's
    /// exit status and metrics text), writing its files when they are not
    /// here (the ranks share no file system).
    void recordReport(size_t c, ExitStatus code, const std::string& metricsText);

    /// A case's status as the progress lines and summary.md show it:
    /// "crashed (SIGSEGV)" for a crash, else the status's name.
    std::string statusText(size_t c) const;
    /// The number of cases per status name (sorted by name).
    std::map<std::string, int> statusCounts() const;
    const std::vector<CaseRecord>& records() const { return m_records; }
    /// Writes DIR/results.csv and DIR/summary.md (title: what summary.md's
    /// heading names, e.g. the study file).
    void writeTables(const std::string& title) const;

private:
    std::vector<MatColumn> resultColumns(const std::set<std::string>& metricNames) const;
    CaseOutcome record(size_t c, ExitStatus code, int signal, const std::string& text);
    bool keepsCaseFiles() const;
    bool loadFinished(size_t c);

    Study m_study;
    Config m_base;
    std::set<std::string> m_baseKeys;
    SweepOutput m_out;
    size_t m_width = 4;
    std::vector<CaseRecord> m_records;
    /// With sweep.save = all: each case's rows of time series (both models' when it compares).
    std::vector<double> m_seriesRows;
};

/// How a scheduler runs one case: Sweep::runInProcess, or (the CLI's
/// --isolate) a child process recorded by Sweep::recordProcess.
using CaseRunner = std::function<CaseOutcome(size_t c)>;

/// Runs the cases `which` of a sweep on `workers` threads (Batch.h's
/// parallelFor; 0: availableWorkers()): each prepared (prepareCase), then run
/// by `run` (null: sweep.runInProcess). onDone(c, outcome, running) is called
/// from the worker thread as each case ends, one call at a time, with the
/// number of cases still running; also for a case a stop request ended
/// (outcome.interrupted: not recorded), after which no further case starts.
/// The sweep's own failures (a file that cannot be written) are rethrown
/// after every thread has ended.
void runSweepCases(Sweep& sweep, const std::vector<size_t>& which, int workers,
                   const std::function<void(size_t c, CaseOutcome& outcome, size_t running)>& onDone,
                   const CaseRunner& run = {});

/// Flattens a metrics.json text to numeric fields and the status; throws
/// std::runtime_error when the text is not complete JSON or not an object.
std::map<std::string, double> flattenMetrics(const std::string& json, std::string* status = nullptr);

/// The exit status recorded under key in flattened metrics (a sweep.json's
/// exit_code): 0 when absent, 1 (an error) when it is not an integer 0..255.
int recordedExitCode(const std::map<std::string, double>& metrics, const std::string& key);

}  // namespace vrths
