// reference() of a link's ReferenceSource (TableLink, OpenFrescoServer),
// whose every sample goes through references(): the one table's x_r[k].
#pragma once

#include <stdexcept>
#include <string>

#include "models/Signals.h"

namespace vrths {

/// x_r[k] of `source` through its references(k, t, &y, ...) when it drives
/// one table; `tables` != 1 is a logic error naming `who`.
inline double singleReference(ReferenceSource& source, size_t tables, const char* who, long k, double t,
                              const Measurement& y) {
    if (tables != 1) throw std::logic_error(std::string(who) + ": reference() of several tables");
    double xr = 0;
    source.references(k, t, &y, &xr);
    return xr;
}

}  // namespace vrths
