// Fuzz harness of the run-directory readers of `vrths render` and `vrths
// plot` (render/RunRecording.h: RunRecording::load with TimeSeries::readCsv,
// readIniFile, readJsonFile; the bridge geometry by parseRealList). The input is up to three
// files separated by a line "%%": timeseries.csv, config.ini, metrics.json
// (a part left out: no such file). Any bytes either load a recording whose
// scene can be taken at its start, middle and end, or fail with a
// ConfigError of one short printable line.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "FuzzSupport.h"
#include "models/Config.h"
#include "render/RunRecording.h"

using namespace vrths;
namespace fs = std::filesystem;

namespace {

/// The run directory of this process, made anew for every input.
const std::string& runDir() {
    static const std::string dir = [] {
        const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
        return (base / ("vrths-fuzz-run-" + std::to_string(::getpid()))).string();
    }();
    return dir;
}

void put(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::string parts[3];
    size_t n = 0, begin = 0;
    for (; n < 3; ++n) {
        const size_t sep = n < 2 ? text.find("\n%%\n", begin) : std::string::npos;
        parts[n] = text.substr(begin, sep == std::string::npos ? std::string::npos : sep - begin);
        if (sep == std::string::npos) break;
        begin = sep + 4;
    }
    try {
        parseRealList("bridge.spans", parts[1].substr(0, 4096));
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    }
    const std::string& dir = runDir();
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir);
    put(dir + "/timeseries.csv", parts[0]);
    if (n >= 1) put(dir + "/config.ini", parts[1]);
    if (n >= 2) put(dir + "/metrics.json", parts[2]);
    try {
        const RunRecording r = RunRecording::load(dir);
        const double t0 = r.startTime(), t1 = r.endTime();
        for (double t : {t0, 0.5 * (t0 + t1), t1}) {
            const SceneState s = r.stateAt(t);
            if (s.coordinates.size() != size_t(r.specimen().numCoordinates()))
                fuzz::violated("a coordinate without its value", dir);
            if (r.hasBridge() && s.midspans.size() != r.bridge().spans.size())
                fuzz::violated("a span without its midspan", dir);
        }
        r.maxTableDisplacement();
        r.maxMassDisplacement();
        r.maxMidspanDeflection();
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    } catch (const std::exception& e) {
        fuzz::violated("RunRecording::load threw something else than ConfigError", e.what());
    }
    return 0;
}
