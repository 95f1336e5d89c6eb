#include "VbiParams.h"

namespace vrths {

std::vector<ParamSpec> vbiParameterSpecs() {
    using T = ParamType;
    using C = ParamCheck;
    return {
        {"run.speed_kmh", T::Real, "350", "km/h", "train speed (the paper: 350 km/h)", C::Positive, {}},
        {"gravity", T::Real, "9.81", "m/s^2", "gravitational acceleration (enters F_I of Eq. 12 only)",
         C::NonNegative, {}},
        {"run.approach", T::Real, "10", "m",
         "the wheel starts this far before the first span, in static equilibrium (chosen)", C::NonNegative, {}},
        {"run.lead_out", T::Real, "1", "s", "run time after the wheel has left the last span (chosen)",
         C::NonNegative, {}},
        {"load", T::Choice, "quarter-vehicle", "-",
         "load on the bridge: the quarter vehicle (Eq. 12) or a moving constant force (validation)",
         C::None, {"quarter-vehicle", "moving-force"}},
        {"load.force", T::Real, "52687", "N",
         "moving constant force (chosen: the Tab. 1 vehicle's weight, 5370.75 kg x 9.81)", C::NonNegative, {}},
    };
}

VbiParams VbiParams::fromConfig(const Config& cfg) {
    VbiParams p;
    p.speed = cfg.getReal("run.speed_kmh") / 3.6;
    p.gravity = cfg.getReal("gravity");
    p.approach = cfg.getReal("run.approach");
    p.leadOut = cfg.getReal("run.lead_out");
    p.load = cfg.getString("load") == "moving-force" ? LoadKind::MovingForce : LoadKind::QuarterVehicle;
    p.force = cfg.getReal("load.force");
    return p;
}

}  // namespace vrths
