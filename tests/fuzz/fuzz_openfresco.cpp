// Fuzz harness of the OpenFresco server's reader of a client's sizes
// (apps/link/OpenFresco.h readElementHeader, refusalOf): the first 44 bytes
// are the element variant's 11 little-endian int32 (a shorter input is
// padded with zeros); the sizes are either served, and then keep the
// invariants the server's buffers rely on (one displacement, no force
// control, each block 0 or 1, the command and the trial and the answer
// within dataSize, dataSize at most 65536), or refused with a short
// printable reason. Nothing throws.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "FuzzSupport.h"
#include "apps/link/OpenFresco.h"

using namespace vrths;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    unsigned char header[44] = {};
    std::memcpy(header, data, size < sizeof header ? size : sizeof header);
    std::string why;
    FrescoSizes s;
    try {
        s = readElementHeader(header);
        why = refusalOf(s);
    } catch (const std::exception& e) {
        fuzz::violated("the sizes' reader threw", e.what());
    }
    if (!why.empty()) {
        fuzz::checkMessage(why);
        return 0;
    }
    long trial = 1, answer = 0;
    for (int i = 0; i < 5; ++i) {
        if (s.ctrl[i] < 0 || s.ctrl[i] > 1 || s.daq[i] < 0 || s.daq[i] > 1)
            fuzz::violated("a served block is not 0 or 1", std::to_string(i));
        trial += s.ctrl[i];
        answer += s.daq[i];
    }
    if (s.ctrl[0] != 1 || s.ctrl[3] != 0)
        fuzz::violated("served without one displacement, or with a force", "");
    if (s.dataSize < trial || s.dataSize < answer || s.dataSize > 65536)
        fuzz::violated("served sizes that do not fit dataSize", std::to_string(s.dataSize));
    return 0;
}
