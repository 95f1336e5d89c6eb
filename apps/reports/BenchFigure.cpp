#include "BenchFigure.h"

#include <cstdio>

#include "render/Figures.h"

namespace vrths {

namespace {

DurationBins binsOf(const std::string& label, const std::vector<DurationHistogram::Bin>& bins) {
    DurationBins d;
    d.label = label;
    for (const auto& b : bins) {
        d.lower.push_back(b.lower);
        d.upper.push_back(b.upper);
        d.count.push_back(b.count);
    }
    return d;
}

}  // namespace

std::vector<std::string> writeRealtimeLatencyFigure(const BenchResult& b, const std::string& basePath) {
    const RealtimeCase& rt = b.realtime;
    const auto figures = [&](const char* key) {
        char text[96];
        std::snprintf(text, sizeof text, "p50 %.1f, p99 %.1f, max %.0f us", rt.microseconds(key, "p50"),
                      rt.microseconds(key, "p99"), rt.microseconds(key, "max"));
        return std::string(text);
    };
    const std::string title = "chirp drc 20 s paced at 1 kHz (" + rt.scheduler() +
                              "): " + std::to_string(rt.count("overruns")) + " overruns";
    const Figure f = durationHistogramFigure(
        title, {binsOf("wake-up lateness: " + figures("wake_lateness_s"), b.realtime.lateness),
                binsOf("compute time: " + figures("compute_time_s"), b.realtime.compute)});
    return writeFigureFiles(f, basePath);
}

}  // namespace vrths
