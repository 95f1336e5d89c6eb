#include "Modes.h"

#include <cmath>
#include <cstdio>

#include "apps/runs/Modes.h"

namespace vrths {

ExitStatus modesCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;
    const std::vector<SpecimenMode> modes = specimenModesOf(cfg);
    const JsonObject json = modesJson(cfg);  // checks everything before anything is written
    const bool published = json.json().contains("source");
    const bool car = json.json()["specimen"] == "car";
    std::printf("modes of the %s with the wheel sets held fixed (undamped frequencies):\n",
                car ? "car" : "quarter vehicle");
    std::printf("%3s  %10s  %8s  %-38s%s\n", "#", "f [Hz]", "zeta", "label",
                published ? "  published [Hz]" : "");
    for (size_t i = 0; i < modes.size(); ++i) {
        const SpecimenMode& m = modes[i];
        std::printf("%3zu  %10.4f  %8.4f  %-38s", i + 1, m.frequencyHz, m.dampingRatio,
                    (m.label + (m.overdamped ? " (overdamped)" : "")).c_str());
        if (published) std::printf("  %.2f", publishedCarFrequencyHz(m.label));
        std::printf("\n");
    }
    if (published) std::printf("published: %s\n", json.json()["source"].get<std::string>().c_str());
    if (!cl.json.empty()) json.write(cl.json);
    return kExitOk;
}

}  // namespace vrths
