#pragma once
// Parameters of a vehicle-bridge run (`vrths vbi`, docs/MODEL.md sections 6-7;
// keys, defaults and units: params() and docs/PARAMETERS.md).
//
// Coordinates. The recumbent vehicle's table axis is the vertical, UPWARD
// positive (so Eq. 12, F_I = (m_c + m_b + m_w) g + m_c a_c + m_b a_b + m_w a_t,
// is the downward force on the bridge with upward accelerations). The bridge
// deflection w is DOWNWARD positive (ModalBridge.h), so the track under the
// wheel, sent to the table, is y = -w(x_v) + z(x_v), z the irregularity
// elevation. The wheel position along the track x_v is measured from the left
// support of the first span: x_v(t) = -run.approach + v t.
// Chosen defaults: run.approach = 10 m, 0.1 s at 350 km/h for the
// controllers' estimators to settle on a flat track; run.lead_out = 1 s, two
// periods of the 2.02 Hz first mode of free vibration.
//
// The full train: docs/MODEL.md section 7 (train = off, constant, vehicles;
// the numerical vehicles' train.vehicle scaling: scaledVehicle,
// bridge/QuarterVehicleChain.h).
// Geometry of car c = 0..cars-1 (front of the train first): its front end
// c * car_length behind the train's front, its bogie centres
// (car_length -/+ bogie_spacing) / 2 behind its front end, each bogie's two
// axles wheelbase / 2 before and behind the bogie centre. Axle i's offset d_i
// is its distance behind the first axle (d_1 = 0); axle i is at
// x_front(t) - d_i, x_front(t) = -run.approach + v t: the first axle starts
// run.approach before the bridge, the run lasts until the last axle has left
// it plus run.lead_out. x_v(t) = x_front(t) - d_p for the physical axle p.
// With the CRH380A defaults the axles repeat every car length d = 25 m:
// resonance at v = f d / i (i = 1, 2, ...).
// The whole car (specimen = car, docs/MODEL.md section 14.7) leads its
// consist: axleOffsets start with its four axles' d_i = 0, 2 l_t, 2 l_c,
// 2 l_c + 2 l_t, the first is the physical axle.

#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"
#include "models/Parameters.h"

namespace vrths {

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

    /// The physical axle (the quarter vehicle on the table), x_v(t) [m].
    double positionAt(double t) const { return -approach - axleOffsets[size_t(physicalAxle)] + speed * t; }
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
        const double front = frontAt(t);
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
        const double front = frontAt(t);
        int j = 0;
        for (size_t i = 0; i < axleOffsets.size(); ++i)
            if (!isPhysical(i)) f(j++, front - axleOffsets[i]);
    }
    static VbiParams fromConfig(const Config& cfg);
    /// The vehicle-bridge run's keys: declarations and reader (VbiParams.cpp).
    static const ParamList<VbiParams>& params();
};

}  // namespace vrths
