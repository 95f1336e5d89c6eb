#pragma once
// A sweep: the cases of a study (Study.h) run through the run API and
// recorded in one directory, one row per case in results.csv. The one
// implementation of a sweep's cases and records: `vrths sweep`
// (apps/cli/Sweep.h: options, printing, and the schedulers' process and MPI
// plumbing) and Python's vrths.sweep both stand on it, so the same study
// gives the same results.csv and summary.md either way.
//
// Study file (INI), read by readStudy (Study.h):
//   [base]    any config keys, the same for every case (`controller = drc`)
//   [axes]    the keys to vary, each a comma list (`controller = outer,drc`)
//             or a range a:b[:step] (`run.speed_kmh = 200:400:10`; the step
//             defaults to 1, the range includes b when it lands on it);
//             a list-valued key separates its values by ';'
//             (`vehicle.masses = 514,4223.25; 600,4223.25`), and so may any key
//   [linked]  keys that follow an axis (`table.scale = tables: 8,4,2`): in
//             each case the value at the place of that axis's value (Study.h)
//   [sweep]   mode = grid|random       grid: every combination, the first
//                                      axis varying slowest; random: `samples`
//                                      cases, each axis drawn independently
//             samples = N              random mode: number of cases
//             seed = S                 random mode: seed of the draws
//             command = vbi|chirp      the command each case runs (default vbi)
//             compare_standard = on|off  vbi: also run the standard model (off)
//   In random mode a list or a stepped range is drawn uniformly from its
//   values; a range a:b without a step is uniform on [a, b] (an integer key:
//   on the integers a..b).
//
// A case's configuration, the one composition: the built-in defaults, then
// the base (`vrths sweep --config FILE` and the keys on its command line,
// none the study sets itself; Python's base configuration), then
// [base], then the case's axis values and linked values (Study::caseValues). Every case's configuration is
// composed and checked when the Sweep is made, before anything is written
// (each key's value, the controller, a standard model only for vbi, vbi's
// bridge and train): a ConfigError naming the case (exit 2). What only the
// run itself checks (Case, Run.h) makes the case "bad-input" when it runs.
//
// Case c is `caseId(c)` (its number, zero-padded to at least 4 digits) and
// lives in DIR/cases/<id>: case.ini (its parameters: the command, [base] and
// its axis values; compared on a resume), the run's own files (config.ini,
// metrics.json, and with sweep.save = all timeseries.csv), log.txt (the
// warnings and errors it printed), sweep.json ({"exit_code": N}, written
// last: it marks the case finished). A case that throws is recorded as
// bad-input (a ConfigError, exit_code 2) or error (any other exception,
// exit_code 1), one that trips an interlock as interlock (exit_code 3), one
// whose own process a signal ended (run by the CLI with --isolate) as
// crashed (exit_code 128 + the signal, with "signal" and "signal_name" in
// its sweep.json and metrics.json); either way the sweep goes on. For a case
// without metrics of its own the sweep writes its metrics.json:
// {"status": ..., "sweep_exit_code": N[, "signal": S, "signal_name": ...]}.
//
// What is kept, key sweep.save (in [base], the base, or on the CLI's command
// line, which wins; it is not part of a case's parameters):
//   summary   DIR/results.csv, DIR/summary.md and DIR/study.ini only
//   metrics   (default) also each case's directory as above, without its
//             timeseries.csv
//   all       also each case's timeseries.csv (and standard/timeseries.csv)
// Resume: a case whose directory holds a complete metrics.json (not of an
// interrupted run) and sweep.json for the same parameters (case.ini), and
// with `all` its timeseries.csv, is finished: a sweep started again runs only
// the others (their directories emptied first). With `summary` nothing of a
// case is kept, so every case runs again.
//
// Outputs: DIR/results.csv (one row per case, sorted by case id: case, the
// axis values, status, exit_code, then every numeric metric in a fixed,
// sorted column order; nested objects flattened as `standard.x`, short
// arrays of numbers as `name_1..name_K` plus `name_max`, an array's other
// elements as `name_i.x` (the car's `standard.tables_2.wheelset_nrms_error_percent`,
// table 2's); the values are read back from
// each case's metrics.json text however it ran), DIR/summary.md (counts per
// status, the table of the main metrics, and for each numeric axis the
// min/median/max of the main metrics per axis value), and with
// SweepOutput::mat DIR/results.mat: results.csv's columns for MATLAB/Octave
// (MatFile.h). output.mat on the sweep's command line asks for that table
// only; in [base] or --config FILE it is every case's key too, so each case
// writes its own results.mat as well.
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
    /// base: the defaults with --config FILE (or Python's base) applied.
    /// Composes and checks every case's configuration (ConfigError naming the
    /// case); writes nothing.
    Sweep(Study study, Config base, SweepOutput output);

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

    /// An estimate of the bytes the sweep writes into DIR (docs/SWEEPS.md,
    /// "Disk space"), for the cases not finished there before (no sweep.json
    /// in their directory): each case's directory and record files (case.ini,
    /// config.ini, metrics.json, sweep.json), each rounded up to whole blocks
    /// of blockBytes (the file system's); with sweep.save = all also its time
    /// series, its rows times the fewest columns a run of its command records
    /// times the fewest bytes a value takes (Sweep.cpp: 18 columns for chirp,
    /// 25 for vbi, 10 bytes); and a row of results.csv per case. It leaves out
    /// what not every case writes (log.txt, a case's own results.mat,
    /// track_profile.csv): it errs low, never refusing a sweep that fits.
    /// counted: the number of cases counted.
    double estimatedBytes(double blockBytes, size_t* counted = nullptr) const;

    /// Creates DIR (and DIR/cases when case directories are written) and
    /// copies the study file to DIR/study.ini (when studyFile is not "").
    /// ConfigError on key "out" when DIR cannot be made, and before anything
    /// is written when estimatedBytes exceeds the free space of the file
    /// system DIR is on (statvfs of DIR or its nearest existing ancestor),
    /// the message saying both in binary units (KiB, MiB, GiB, ...).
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
    void writeResultsMat(const std::set<std::string>& metricNames) const;
    CaseOutcome record(size_t c, ExitStatus code, int signal, const std::string& text);
    bool keepsCaseFiles() const;
    bool loadFinished(size_t c);

    Study m_study;
    Config m_base;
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
