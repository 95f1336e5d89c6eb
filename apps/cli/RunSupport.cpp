#include "RunSupport.h"

#include <unistd.h>

#include <cstdio>

namespace vrths {

Progress::Progress(bool enabled) : m_enabled(enabled), m_tty(isatty(2)) {}

void Progress::update(const std::string& label, long k, double t, double endTime) {
    if (!m_enabled || k % 64 != 0) return;
    if (label != m_label) {  // a new run (vbi --compare-standard runs two)
        finish();
        m_label = label;
        m_start = Clock::now();
        m_lastPrint = -1;
        m_lastDecile = -1;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - m_start).count();
    if (wall < 1.0) return;
    const int percent = int(100.0 * t / endTime);
    if (m_tty) {
        if (wall - m_lastPrint < 0.25) return;
        std::fprintf(stderr, "\r%s: t = %.2f / %.2f s (%3d %%), %.1f s wall", m_label.c_str(), t, endTime,
                     percent, wall);
    } else {
        if (percent / 10 <= m_lastDecile) return;
        m_lastDecile = percent / 10;
        std::fprintf(stderr, "%s: t = %.2f / %.2f s (%d %%)\n", m_label.c_str(), t, endTime, percent);
    }
    m_lastPrint = wall;
    m_printed = true;
}

void Progress::finish() {
    if (m_printed && m_tty) std::fprintf(stderr, "\n");
    m_printed = false;
}

std::string outputDir(const CommandLine& cl) { return cl.out.empty() ? "runs/" + cl.command : cl.out; }

void warn(const std::string& text) {
    if (!text.empty()) std::fprintf(stderr, "vrths: warning: %s\n", text.c_str());
}

std::string pluginHeader(const CommandLine& cl) {
    std::string head;
    for (const auto& p : cl.plugins)
        head += "# written with --plugin " + p + " (pass it again to reproduce this run)\n";
    return head;
}

}  // namespace vrths
