#pragma once
// Parameters of a vehicle-bridge run (`vrths vbi`, docs/MODEL.md sections 6-7).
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
//
// The full train. `train = off` (default, the paper's case: the
// quarter vehicle alone). `train = constant`: a consist of train.cars equal
// cars; every axle but train.physical_axle is a constant moving load
// train.axle_load on the bridge of the numerical substructure (and of the
// standard models), the physical quarter vehicle sits under the chosen axle.
// `train = vehicles`: under every other axle a numerical quarter vehicle
// (bridge/QuarterVehicleChain.h: the physical one's chain structure, sprung
// masses on suspensions above a wheel that follows the track under it,
// y_j = -w(x_j) + z(x_j), rigidly), integrated with the bridge in the
// numerical substructure (VbiSubstructure.h: staggered coupling) and exactly
// coupled in the standard models; its wheel-rail force
// R_j = W_j + F_0j + m_wj y_j'' (Eq. 12 for that vehicle) loads the bridge.
// Its parameters (train.vehicle):
//   axle-load (default) the physical vehicle (vehicle.* keys) with every
//             mass, stiffness and damping scaled by
//             train.axle_load / ((m_w + sum m_i) g): its static load is
//             train.axle_load, as with train = constant (so switching
//             constant -> vehicles adds the suspension dynamics and keeps
//             the train's weight), its natural frequencies and damping
//             ratios are the physical vehicle's (Tab. 1: x 2.70);
//   copy      the physical vehicle itself (static load its weight, 52687 N).
// Geometry of car c = 0..cars-1 (front of the train first): its front end
// c * car_length behind the train's front, its bogie centres
// (car_length -/+ bogie_spacing) / 2 behind its front end, each bogie's two
// axles wheelbase / 2 before and behind the bogie centre. Axle i's offset d_i
// is its distance behind the first axle (d_1 = 0); axle i is at
// x_front(t) - d_i, x_front(t) = -run.approach + v t: the first axle starts
// run.approach before the bridge, the run lasts until the last axle has left
// it plus run.lead_out. x_v(t) = x_front(t) - d_p for the physical axle p.
//   train.cars           8      CRH380A: 8-car consist
//   train.car_length     25     [m] CRH380A intermediate car over couplers
//                               (the end cars are 26.5 m; chosen equal)
//   train.bogie_spacing  17.5   [m] CRH380A bogie centre distance
//   train.wheelbase      2.5    [m] CRH380A bogie wheelbase
//   train.axle_load      142245 [N] 14.5 t x 9.81 (CRH380A axle load <= 15 t)
//   train.physical_axle  1      which axle (1 = the first) carries the
//                               physical quarter vehicle; its load is F_I
//   train.vehicle   axle-load   the numerical vehicles (train = vehicles)
//   With these the axles repeat every car length d = 25 m: resonance at
//   v = f d / i (i = 1, 2, ...).
// The whole car (specimen = car, docs/MODEL.md section 14.7) is its own
// consist: axleOffsets are its four axles' d_i = 0, 2 l_t, 2 l_c,
// 2 l_c + 2 l_t (train must be off), the first is the physical axle.

#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"
#include "models/Parameters.h"

namespace vrths {

std::vector<ParamSpec> vbiParameterSpecs();

enum class LoadKind { QuarterVehicle, MovingForce };
enum class TrainKind { Off, Constant, Vehicles };

/// Offsets d_i [m] of the consist's axles behind its first axle (d_1 = 0).
std::vector<double> trainAxleOffsets(int cars, double carLength, double bogieSpacing, double wheelbase);

struct VbiParams {
    /// run.speed_kmh's default: the paper's 350 km/h (the key is in km/h, the field in m/s).
    static constexpr double kDefaultSpeedKmh = 350.0;
    double speed = kDefaultSpeedKmh / 3.6;  // v [m/s]
    double gravity = 9.81;                  // g [m/s^2]
    double approach = 10.0;                 // [m]
    double leadOut = 1.0;                   // [s]
    LoadKind load = LoadKind::QuarterVehicle;
    double force = 52687.0;  // [N]
    TrainKind train = TrainKind::Off;
    std::vector<double> axleOffsets{0.0};  // d_i [m], the physical axle's included
    int physicalAxle = 0;                  // index p into axleOffsets (0-based)
    /// The specimen's wheel sets, axles p .. p + physicalAxles - 1 (1 for
    /// the quarter vehicle, 4 for the car); every other axle is the train's.
    int physicalAxles = 1;
    double axleLoad = 142245.0;  // [N] every other axle's constant (or static) load
    VehicleParams trainVehicle;  // train = vehicles: the numerical quarter vehicle

    /// Offset of the physical axle behind the first one [m].
    double physicalOffset() const { return axleOffsets[size_t(physicalAxle)]; }
    /// The physical axle (the quarter vehicle on the table), x_v(t) [m].
    double positionAt(double t) const { return -approach - physicalOffset() + speed * t; }
    /// Run duration for a bridge of the given total length [s]: until the
    /// last axle has left the bridge, plus lead_out.
    double duration(double bridgeLength) const {
        return (approach + axleOffsets.back() + bridgeLength) / speed + leadOut;
    }
    /// Calls f(x [m], F [N]) for every constant axle load of the train at
    /// time t (train = constant only); allocation-free.
    template <class F>
    void forEachTrainLoad(double t, F&& f) const {
        if (train != TrainKind::Constant) return;
        const double front = -approach + speed * t;
        for (size_t i = 0; i < axleOffsets.size(); ++i)
            if (!isPhysical(i)) f(front - axleOffsets[i], axleLoad);
    }
    /// Numerical quarter vehicles (train = vehicles: every axle but the
    /// physical one; else none).
    int numTrainVehicles() const {
        return train == TrainKind::Vehicles ? int(axleOffsets.size()) - physicalAxles : 0;
    }
    /// Whether axle i is one of the specimen's.
    bool isPhysical(size_t i) const {
        return int(i) >= physicalAxle && int(i) < physicalAxle + physicalAxles;
    }
    /// The numerical vehicles' offsets d_i behind the first axle [m], in
    /// vehicle order (empty unless train = vehicles).
    std::vector<double> trainVehicleOffsets() const {
        std::vector<double> d;
        for (size_t i = 0; i < axleOffsets.size() && train == TrainKind::Vehicles; ++i)
            if (!isPhysical(i)) d.push_back(axleOffsets[i]);
        return d;
    }
    /// The first axle's position x_front(t) [m].
    double frontAt(double t) const { return -approach + speed * t; }
    /// Calls f(j, x [m]) for every numerical vehicle j = 0..numTrainVehicles()-1
    /// (front of the train first) at its position at time t; allocation-free.
    template <class F>
    void forEachTrainVehicle(double t, F&& f) const {
        if (train != TrainKind::Vehicles) return;
        const double front = -approach + speed * t;
        int j = 0;
        for (size_t i = 0; i < axleOffsets.size(); ++i)
            if (!isPhysical(i)) f(j++, front - axleOffsets[i]);
    }
    static VbiParams fromConfig(const Config& cfg);
    /// The vehicle-bridge run's keys: declarations and reader (VbiParams.cpp).
    static const ParamList<VbiParams>& params();
};

}  // namespace vrths
