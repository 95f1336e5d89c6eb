#pragma once
// Parameters of a vehicle-bridge run (`vrths vbi`, issue 4, MODEL.md 6-7).
//
// Coordinates. The recumbent vehicle's table axis is the vertical, UPWARD
// positive (so Eq. 12, F_I = (m_c + m_b + m_w) g + m_c a_c + m_b a_b + m_w a_t,
// is the downward force on the bridge with upward accelerations). The bridge
// deflection w is DOWNWARD positive (ModalBridge.h), so the track under the
// wheel, sent to the table, is y = -w(x_v) + z(x_v), z the irregularity
// elevation. The wheel position along the track x_v is measured from the left
// support of the first span: x_v(t) = -run.approach + v t.
//
// Keys (SI in values; speed in km/h as its name says):
//   run.speed_kmh   350      train speed (the paper's 350 km/h)
//   gravity         9.81     [m/s^2] enters only F_I (the vehicle is recumbent)
//   run.approach    10       [m] the wheel starts this far before the first
//                            span, in static equilibrium, the bridge at rest
//                            (chosen: 0.1 s at 350 km/h, time for the
//                            controllers' estimators to settle on a flat track)
//   run.lead_out    1        [s] the run goes on this long after the wheel
//                            has left the last span (chosen: 2 periods of the
//                            2.02 Hz first mode of free vibration)
//   load            quarter-vehicle | moving-force
//   load.force      52687    [N] the moving constant force (chosen: the Tab. 1
//                            quarter vehicle's weight, 5370.75 kg x 9.81)

#include "models/Config.h"

#include <vector>

namespace vrths {

std::vector<ParamSpec> vbiParameterSpecs();

enum class LoadKind { QuarterVehicle, MovingForce };

struct VbiParams {
    double speed = 350.0 / 3.6;  // v [m/s]
    double gravity = 9.81;       // g [m/s^2]
    double approach = 10.0;      // [m]
    double leadOut = 1.0;        // [s]
    LoadKind load = LoadKind::QuarterVehicle;
    double force = 52687.0;      // [N]

    double startPosition() const { return -approach; }
    double positionAt(double t) const { return -approach + speed * t; }
    /// Run duration for a bridge of the given total length [s].
    double duration(double bridgeLength) const { return (approach + bridgeLength) / speed + leadOut; }
    static VbiParams fromConfig(const Config& cfg);
};

}  // namespace vrths
