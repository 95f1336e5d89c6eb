#pragma once
// What the CLI's run commands share around the run API: the progress line
// on stderr, the output directory of a command, warnings, the config.ini
// header naming the plug-ins of a run.

#include <chrono>
#include <mutex>
#include <string>

#include "Cli.h"
#include "apps/runs/Run.h"

namespace vrths {

/// The progress of the commands on stderr, on a terminal only (isatty(2)):
/// one line that rewrites itself with the fraction done, the wall time and
/// the estimated time left (ETA: the wall time so far scaled by the fraction
/// left over the fraction done); nothing in a pipe or a file, where a log
/// wants the results, not the way there. Two kinds of work: a run's
/// simulated time (update, the run API's ProgressCallback through
/// callback(); shown after a second, so short runs print nothing), and
/// counted items (step: sweep cases, tune evaluations, robustness draws,
/// the study's tunings). note() prints a line that must be seen (a failed
/// sweep case) in a pipe too, above the progress line on a terminal.
/// Thread-safe (a sweep's cases end on its worker threads).
class Progress {
public:
    explicit Progress(bool enabled = true);
    void update(const std::string& label, long k, double t, double endTime);
    void step(const std::string& label, long done, long total, const std::string& detail = "");
    void note(const std::string& line);
    void finish();
    ProgressCallback callback() {
        return [this](const std::string& label, long k, double t, double end) { update(label, k, t, end); };
    }

private:
    using Clock = std::chrono::steady_clock;
    void show(const std::string& label, double fraction, const std::string& text, bool afterASecond);
    bool m_tty;
    std::mutex m_mutex;
    std::string m_label;
    Clock::time_point m_start = Clock::now();
    double m_lastPrint = -1;
    bool m_printed = false;
};

/// The output directory of a command ("runs/<command>" unless --out).
std::string outputDir(const CommandLine& cl);
/// Prints a one-line warning on stderr (nothing for "").
void warn(const std::string& text);
/// Comment lines naming the plug-ins a run was made with (config.ini's head).
std::string pluginHeader(const CommandLine& cl);

/// A summary's figure whose size varies by decades (ratios, latencies):
/// three significant digits in fixed notation, decimals = max(0, 2 -
/// floor(log10 |v|)): "2.63", "0.0447", "35.4", "180"; "0" for 0, "n/a"
/// for a non-finite value (null in metrics.json).
std::string threeDigits(double v);
/// A metrics.json number, NaN for null (a non-finite value) or a missing one.
double numberOf(const nlohmann::ordered_json& v);
/// A fixed-format figure ("%.2f" ...), "n/a" for a non-finite value.
std::string figure(const char* format, double v);
/// What a paced run's summary adds from metrics.json's `realtime` (the
/// overruns, the samples missed, the wake-up lateness p50 and p99 in us):
/// ", paced: ..."; "" for a run without it.
std::string pacingSummary(const nlohmann::ordered_json& metrics);
/// A run that did not end ok: one line on stderr naming the command, where
/// and why it stopped and where its samples are kept; its exit status.
ExitStatus reportStop(const std::string& command, const RunResult& r, const std::string& dir);

}  // namespace vrths
