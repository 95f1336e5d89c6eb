#include "RunSupport.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vrths {

Progress::Progress(bool enabled) : m_tty(enabled && isatty(2)) {}

void Progress::update(const std::string& label, long k, double t, double endTime) {
    if (!m_tty || k % 64 != 0) return;
    char text[96];
    std::snprintf(text, sizeof text, "t = %.2f / %.2f s", t, endTime);
    show(label, endTime > 0 ? t / endTime : 1.0, text, true);
}

void Progress::step(const std::string& label, long done, long total, const std::string& detail) {
    if (!m_tty) return;
    const std::string text =
        std::to_string(done) + " / " + std::to_string(total) + (detail.empty() ? "" : " ") + detail;
    show(label, total > 0 ? double(done) / double(total) : 1.0, text, false);
}

void Progress::show(const std::string& label, double fraction, const std::string& text, bool afterASecond) {
    std::lock_guard<std::mutex> lock(m_mutex);
    if (label != m_label) {  // a new run (vbi --compare-standard runs two): its own clock
        if (m_printed) std::fprintf(stderr, "\n");
        if (!m_label.empty()) m_start = Clock::now();
        m_label = label;
        m_lastPrint = -1;
        m_printed = false;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - m_start).count();
    if ((afterASecond && wall < 1.0) || (wall - m_lastPrint < 0.25 && fraction < 1.0)) return;
    char eta[48] = "";
    if (fraction > 0 && fraction < 1) {
        const double left = wall * (1 - fraction) / fraction;
        std::snprintf(eta, sizeof eta, left < 10 ? ", ETA %.1f s" : ", ETA %.0f s", left);
    }
    std::fprintf(stderr, "\r\033[K%s: %s (%3d %%), %.1f s%s", m_label.c_str(), text.c_str(),
                 int(100 * fraction), wall, eta);
    std::fflush(stderr);
    m_lastPrint = wall;
    m_printed = true;
}

void Progress::note(const std::string& line) {
    std::lock_guard<std::mutex> lock(m_mutex);
    std::fprintf(stderr, "%s%s\n", m_printed ? "\r\033[K" : "", line.c_str());
    m_lastPrint = -1;  // the progress line comes back at the next update
    m_printed = false;
}

void Progress::finish() {
    std::lock_guard<std::mutex> lock(m_mutex);
    if (m_printed) std::fprintf(stderr, "\n");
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

double numberOf(const nlohmann::ordered_json& v) { return v.is_number() ? v.get<double>() : NAN; }

std::string figure(const char* format, double v) {
    if (!std::isfinite(v)) return "n/a";
    char text[64];
    std::snprintf(text, sizeof text, format, v);
    return text;
}

std::string threeDigits(double v) {
    if (!std::isfinite(v)) return "n/a";
    if (v == 0) return "0";
    const int decimals = std::max(0, 2 - int(std::floor(std::log10(std::abs(v)))));
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", std::min(decimals, 12), v);
    return text;
}

std::string pacingSummary(const nlohmann::ordered_json& metrics) {
    if (!metrics.contains("realtime")) return "";
    const auto& rt = metrics.at("realtime");
    const auto micro = [](const nlohmann::ordered_json& v) { return threeDigits(1e6 * numberOf(v)); };
    const auto& late = rt.at("wake_lateness_s");
    return ", paced: " + std::to_string(rt.at("overruns").get<long>()) + " overruns, " +
           std::to_string(rt.at("missed_samples").get<long>()) + " missed, wake-up lateness p50 " +
           micro(late.at("p50")) + " us, p99 " + micro(late.at("p99")) + " us";
}

ExitStatus reportStop(const std::string& command, const RunResult& r, const std::string& dir) {
    std::fprintf(stderr, "vrths: %s stopped at t = %.4f s (%s): %s (recorded samples kept in %s)\n",
                 command.c_str(), r.run.stats.simulatedTime, statusName(r.status), r.message.c_str(),
                 dir.c_str());
    return r.exitStatus();
}

}  // namespace vrths
