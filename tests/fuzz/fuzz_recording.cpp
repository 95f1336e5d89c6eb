// Fuzz harness of the identification recording reader (apps/identify/
// Recording.h ColumnMap::parse and readRecording, `vrths identify --data
// FILE --columns .. --units ..`). The input's first line is the --columns
// text, its second the --units text, the rest the CSV file. Any bytes either
// give a recording of at least kMinimumRows rows at a uniform positive step,
// or fail with a ConfigError of one short printable line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "FuzzSupport.h"
#include "apps/identify/Recording.h"
#include "models/Config.h"

using namespace vrths;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::InputFile file("recording.csv");
    const std::string text(reinterpret_cast<const char*>(data), size);
    const size_t a = text.find('\n');
    const size_t b = a == std::string::npos ? std::string::npos : text.find('\n', a + 1);
    const std::string columns = text.substr(0, a);
    const std::string units =
        a == std::string::npos ? "" : text.substr(a + 1, b == std::string::npos ? b : b - a - 1);
    const std::string csv = b == std::string::npos ? "" : text.substr(b + 1);
    try {
        const ColumnMap map = ColumnMap::parse(columns, units);
        fuzz::checkMessage(map.describe());
        const Recording r =
            readRecording(file.write(reinterpret_cast<const uint8_t*>(csv.data()), csv.size()), map);
        if (r.size() < kMinimumRows || r.u.size() != r.size() || r.x.size() != r.size())
            fuzz::violated("a recording short of rows or columns", csv);
        if (!(std::isfinite(r.Ts) && r.Ts > 0)) fuzz::violated("a sample period not finite and > 0", csv);
        for (size_t k = 1; k < r.size(); ++k)
            if (!(r.t[k] > r.t[k - 1])) fuzz::violated("time not increasing", csv);
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    } catch (const std::exception& e) {
        fuzz::violated("the recording reader threw something else than ConfigError", e.what());
    }
    return 0;
}
