#pragma once
// The performance cases of docs/PERFORMANCE.md (`vrths bench`, Python's
// vrths.bench). Speed is measured and reported, never asserted in tests.
//
// Whole runs and the sweep throughput's commands are whole processes of the
// vrths binary, so that each one's peak memory is its own: the caller runs
// them (RunBinary) and this code reads the engine wall time, integrator
// steps and realizations from the metrics.json each wrote. Each runs
// `repeat` times: the fastest is reported, with the median and the slowest
// beside it (a shared VM's speed varies by ~30 % between runs). The
// per-sample costs time, in this process, each call of the code a real-time
// controller runs every sample (a controller update, the numerical bridge
// step) with steady_clock (the clock's own ~20 ns included). Nothing is printed.

#include <functional>
#include <string>
#include <vector>

#include "RunDefaults.h"
#include "apps/link/DurationHistogram.h"
#include "models/Json.h"
#include "models/RunStatus.h"

namespace vrths {

/// What the caller measured of one process of the binary.
struct ProcessMeasurement {
    int exitCode = -1;       ///< its exit status (0: ok; -1: ended by a signal or not started)
    double wallSeconds = 0;  ///< [s]
    double peakMB = 0;       ///< peak resident memory [MiB]
};
/// Runs the vrths binary with `args` (without the program's name; they end
/// with --out DIR) as a child process, to its end.
using RunBinary = std::function<ProcessMeasurement(const std::vector<std::string>& args)>;

/// One whole-run case over its repeats.
struct BenchMeasurement {
    std::string name, engine;
    /// Of the fastest run (the machine's noise only ever adds time): simulated
    /// time, engine wall time (metrics.json), process wall time [s]; the peak
    /// memory is the largest of the repeats [MiB].
    double simulated = 0, engineWall = 0, processWall = 0, peakMB = 0;
    long steps = 0, realizations = 0;
    RunStatus status = RunStatus::Ok;  ///< Ok, or Failed when a process did not exit 0
    int repeats = 1;
    double engineWallMedian = 0, engineWallMax = 0;  ///< over the repeats [s]
    /// simulated / engine wall time [-].
    double realTimeFactor() const { return simulated / engineWall; }
};

/// Process wall times of a whole command over its repeats [s].
struct CommandTiming {
    double fastest = 0, median = 0, slowest = 0;
    RunStatus status = RunStatus::Ok;
};

/// The cost of one call of a per-sample piece [us].
struct SampleCost {
    std::string piece;
    double median = 0, p99 = 0, max = 0;
    /// The 99th percentile as a fraction of the sample period at rateHz [-].
    double p99FractionOf(double rateHz) const { return p99 / (1e6 / rateHz); }
};

/// The real-time case: `vrths chirp --controller drc --realtime on` (20 s
/// at 1 kHz) as one process of the binary.
struct RealtimeCase {
    RunStatus status = RunStatus::Ok;  ///< Ok, or Failed when the process did not exit 0
    JsonObject realtime;               ///< its metrics.json "realtime" object (apps/link/Pacer.h)
    /// Wake-up lateness and compute time of its samples 1.. (timeseries.csv
    /// wake_lateness, compute_time), binned as DurationHistogram bins [s]:
    /// the figure of `vrths bench` (apps/reports/BenchFigure.h).
    std::vector<DurationHistogram::Bin> lateness, compute;
    /// realtime.<duration>.<quantile> in microseconds, e.g. ("wake_lateness_s",
    /// "p99"); NaN when absent.
    double microseconds(const std::string& duration, const std::string& quantile) const;
    /// realtime.<key> (overruns, missed_samples, paced_samples); -1 when absent.
    long count(const std::string& key) const;
    /// realtime.scheduler ("?" when absent).
    std::string scheduler() const;
};

struct BenchOptions {
    int repeat = kBenchRepeat;  ///< runs of each whole-run case and command (1..kMaxBenchRepeat)
    long samples = 200000;      ///< timed calls of each per-sample piece (>= 1)
};

struct BenchResult {
    std::string machine;  ///< the CPU's model name (/proc/cpuinfo)
    long cores = 0;       ///< online processors
    /// Which Simbody this process runs with (SimbodyBuild): the binary's
    /// when it is this process's program; Debian's binary and the Release
    /// build differ by ~2x.
    std::string engineBuild, simbodyVersion, simbodyDescription;
    int repeat = 1;
    long samples = 0;
    std::vector<BenchMeasurement> runs;            ///< chirp and vbi drc on both engines
    CommandTiming sweep, sweepIsolated, chirp400;  ///< the sweep throughput's three commands
    std::vector<BenchMeasurement> rateScaling;     ///< chirp drc at control.rate_hz 1000, 2048, 4096
    std::vector<BenchMeasurement> modeScaling;     ///< vbi drc with 10, 30, 100 modes a span
    std::vector<SampleCost> perSample;             ///< controller updates, bridge steps
    RealtimeCase realtime;                         ///< the paced run
    /// Fastest sweep / fastest 400 s chirp (target <= 1).
    double sweepToChirp() const { return sweep.fastest / chirp400.fastest; }
    double sweepToChirpMedian() const { return sweep.median / chirp400.median; }
    /// Median --isolate sweep / median in-process sweep.
    double isolatedToInProcessMedian() const { return sweepIsolated.median / sweep.median; }
    /// The --json document (docs/PERFORMANCE.md).
    JsonObject json() const;
};

/// Measures every case; stage(text) before each group of them. ConfigError
/// (keys repeat, samples) when an option is out of its range.
BenchResult runBench(const BenchOptions& options, const RunBinary& runBinary,
                     const std::function<void(const std::string& text)>& stage = {});

}  // namespace vrths
