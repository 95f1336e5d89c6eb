#pragma once
// The instants an axle is over a support. There the track's slope under it
// kinks (the deflection line of two spans meets at an angle, and the mode
// shapes of the span it leaves are not those of the span it enters), so a
// wheel set following the track has a velocity jump; the continuous
// standard models stop their integrators there rather than step across it.

#include <algorithm>
#include <vector>

#include "ModalBridge.h"
#include "VbiParams.h"

namespace vrths {

/// The times [s], ascending, at which an axle of vbi.axleOffsets is over a
/// support X of the bridge: t = (X + run.approach + d_i) / v.
inline std::vector<double> supportPassageTimes(const ModalBridge& bridge, const VbiParams& vbi) {
    std::vector<double> t;
    for (int span = 0; span < bridge.numSpans(); ++span)
        for (const double X : {bridge.spanStart(span), bridge.spanStart(span) + bridge.spanLength(span)})
            for (const double d : vbi.axleOffsets) t.push_back((X + vbi.approach + d) / vbi.speed);
    std::sort(t.begin(), t.end());
    return t;
}

}  // namespace vrths
