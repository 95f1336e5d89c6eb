#pragma once
// A short seismic record for fast tests of the seismic case.

#include <fstream>
#include <string>

#include "TestSupport.h"
#include "bridge/SeismicData.h"

namespace vrths::test {

/// `seconds` of El Centro (unscaled) from its first motion at 5 s, shifted
/// to start at 0, as a record file (seismic.record = file); its path.
inline std::string shortElCentroFile(double seconds) {
    const GroundMotion g = benchmarkRecord("el-centro");
    const std::string path = tempPath("el_centro_short") + ".csv";
    std::ofstream f(path);
    f.precision(17);
    f << "t,a_g\n";
    for (size_t i = 0; i < g.t.size() && g.t[i] <= 5 + seconds; ++i)
        if (g.t[i] >= 5) f << g.t[i] - 5 << "," << g.a[i] << "\n";
    return path;
}

}  // namespace vrths::test
