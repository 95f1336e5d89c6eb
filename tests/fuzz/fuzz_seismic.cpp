// Fuzz harness of the seismic case's readers (bridge/SeismicData.h:
// parseRecordCsv, `seismic.record = file`; parseFrameJson,
// `seismic.partition = file`). The input's first byte chooses the reader
// (even: a record, odd: a frame), the rest is the file's text. Any bytes
// either give a record of at least 2 samples, t strictly increasing, every
// value and every interpolation finite, or a frame of square, equally sized,
// finite M, K, C with M's (1,1) entry positive; or fail with a ConfigError
// of one short printable line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "FuzzSupport.h"
#include "bridge/SeismicData.h"
#include "models/Config.h"

using namespace vrths;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    try {
        if (data[0] & 1) {
            const FrameMatrices f = parseFrameJson(text, "seismic.frame_file", "frame.json");
            const auto n = f.M.rows();
            if (n < 1 || f.M.cols() != n || f.K.rows() != n || f.K.cols() != n || f.C.rows() != n ||
                f.C.cols() != n)
                fuzz::violated("a frame not square or of unequal sizes", "");
            if (!f.M.allFinite() || !f.K.allFinite() || !f.C.allFinite())
                fuzz::violated("a frame not finite", "");
            if (!(f.M(0, 0) > 0)) fuzz::violated("a frame whose floor 1 has no mass", "");
        } else {
            const GroundMotion g = parseRecordCsv(text, "seismic.file", "record.csv");
            if (g.t.size() < 2 || g.a.size() != g.t.size())
                fuzz::violated("a record of fewer than 2 samples", "");
            for (size_t i = 1; i < g.t.size(); ++i)
                if (!(g.t[i] > g.t[i - 1])) fuzz::violated("a record whose t does not increase", "");
            for (double f : {0.0, 0.25, 0.5, 0.99, 1.0}) {
                const double a = g.at(g.t.front() + f * (g.t.back() - g.t.front()));
                if (!std::isfinite(a)) fuzz::violated("an interpolation not finite", std::to_string(a));
            }
        }
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    } catch (const std::exception& e) {
        fuzz::violated("a seismic reader threw something else than ConfigError", e.what());
    }
    return 0;
}
