#pragma once
// Little-endian numbers in byte buffers, whatever the host's order: the
// vrths link's messages (LinkProtocol.h) and OpenFresco's (OpenFresco.h,
// whose peers are little-endian x86 machines in practice; see docs/LINK.md).

#include <cstdint>
#include <cstring>
#include <vector>

namespace vrths::le {

inline void putUnsigned(std::vector<unsigned char>& out, uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
inline uint64_t getUnsigned(const unsigned char* p, int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= uint64_t(p[i]) << (8 * i);
    return v;
}
inline void putDouble(std::vector<unsigned char>& out, double d) {
    uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    putUnsigned(out, bits, 8);
}
inline double getDouble(const unsigned char* p) {
    const uint64_t bits = getUnsigned(p, 8);
    double d = 0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
}
inline int32_t getInt32(const unsigned char* p) { return int32_t(uint32_t(getUnsigned(p, 4))); }

}  // namespace vrths::le
