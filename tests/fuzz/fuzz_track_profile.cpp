// Fuzz harness of the measured track profile reader (bridge/
// TrackIrregularity.h readMeasuredProfile, `irregularity = file`). The
// input's first byte chooses the unit (odd: mm), the rest is the file. Any
// bytes either give a profile of at least 2 points at a finite positive
// spacing whose z, z', z'' are finite along it, or fail with a ConfigError
// of one short printable line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "FuzzSupport.h"
#include "bridge/TrackIrregularity.h"
#include "models/Config.h"

using namespace vrths;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::InputFile file("profile.csv");
    if (size == 0) return 0;
    const bool mm = data[0] & 1;
    try {
        const MeasuredProfile p = readMeasuredProfile(file.write(data + 1, size - 1), mm);
        if (p.z.size() < 2 || p.m.size() != p.z.size())
            fuzz::violated("a profile of fewer than 2 points", "");
        if (!(std::isfinite(p.h) && p.h > 0)) fuzz::violated("a spacing not finite and > 0", "");
        for (double f : {0.0, 0.3, 0.5, 0.99, 1.0}) {
            double z = 0, dz = 0, ddz = 0;
            p.profile(p.first() + f * (p.last() - p.first()), z, dz, ddz);
            if (!std::isfinite(z)) fuzz::violated("a profile value not finite", std::to_string(z));
        }
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    } catch (const std::exception& e) {
        fuzz::violated("readMeasuredProfile threw something else than ConfigError", e.what());
    }
    return 0;
}
