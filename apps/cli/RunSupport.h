#pragma once
// What the CLI's run commands share around the run API: the progress line
// on stderr, the output directory of a command, warnings, the config.ini
// header naming the plug-ins of a run.

#include <chrono>
#include <string>

#include "Cli.h"
#include "apps/runs/Run.h"

namespace vrths {

/// Progress on stderr for runs longer than about a second: one line that
/// rewrites itself on a terminal, a line per 10 % otherwise. callback()
/// adapts it to the run API's ProgressCallback (one run at a time).
class Progress {
public:
    explicit Progress(bool enabled = true);
    void update(const std::string& label, long k, double t, double endTime);
    void finish();
    ProgressCallback callback() {
        return [this](const std::string& label, long k, double t, double end) { update(label, k, t, end); };
    }

private:
    using Clock = std::chrono::steady_clock;
    bool m_enabled;
    bool m_tty;
    std::string m_label;
    Clock::time_point m_start;
    double m_lastPrint = -1;
    int m_lastDecile = -1;
    bool m_printed = false;
};

/// The output directory of a command ("runs/<command>" unless --out).
std::string outputDir(const CommandLine& cl);
/// Prints a one-line warning on stderr (nothing for "").
void warn(const std::string& text);
/// Comment lines naming the plug-ins a run was made with (config.ini's head).
std::string pluginHeader(const CommandLine& cl);

}  // namespace vrths
