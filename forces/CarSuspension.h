#pragma once
// CarSuspension: the whole car's suspensions (docs/MODEL.md section 14.1) as
// one Simbody custom force element, between rigid bodies that bounce and
// pitch (apps/engines/SimbodyCar.h builds them).
//
// Each of the car body and the two bogies is a rigid body whose motion along
// Ground's X axis (the table axis: the car is recumbent) and rotation about
// Ground's Z axis are free; its longitudinal axis xi (forward) is the body's
// -Y axis, so a body point at xi moves along X by z + xi sin(theta) (theta
// nose-up positive). The suspensions act along Ground's X at their points,
// with the deflections taken along X between the two points (the linear
// model's z + xi theta to first order in theta, docs/MODEL.md 14.1):
//   primary, wheel set i (axle box at xi = r_i l_t on bogie j(i)):
//     D1_i = x_wi - (X_box,i - X_box,i rest),  F1_i = k1 D1_i + c1 D1_i'
//     +F1_i on the bogie at the box, -F1_i on the wheel set's carrier
//   secondary, bogie j (pivot at xi = s_j l_c on the body, the bogie's centre):
//     D2_j = (X_tj - X_tj rest) - (X_pivot,j - X_pivot,j rest), F2_j = k2 D2_j + c2 D2_j'
//     +F2_j on the body at the pivot, -F2_j on the bogie at its centre
// x_wi is the displacement along X of the body carrying wheel set i (its
// platen on a Slider along X: the wheel set is rigidly fixed on it), from its
// rest position; Ground holds the wheel set fixed (the modes' condition).
// In the standard model the wheel sets are no bodies: they follow the track
// (WheelsetMotion, the CarBridgeCoupling), and the reaction -F1_i goes to
// the bridge through that element, which asks primaryForces for it.
//
// No state of its own. Points and forces go through Simbody's kinematics
// (station locations and velocities in Ground, forces at body stations), so
// the body's pitch enters through its rigid rotation, not a linear lever.

#include <Simbody.h>

#include <array>
#include <optional>

#include "models/Parameters.h"

namespace vrths {

/// The car's three rigid bodies (0 car body, 1 front bogie, 2 rear bogie),
/// each the pitching body on its bounce mobilizer, and each body origin's
/// rest position along X [m].
struct CarBodies {
    std::array<SimTK::MobilizedBody, 3> body;
    std::array<double, 3> restX{};
};

/// The wheel sets' motion when no body carries them (the standard model's
/// track, forces/CarBridgeCoupling.h).
class WheelsetMotion {
public:
    virtual ~WheelsetMotion() = default;
    /// Each wheel set's displacement and velocity along X from rest [m, m/s],
    /// front to rear; the state realized through Velocity.
    virtual void wheelsets(const SimTK::State& state, double* x, double* v) const = 0;
};

class CarSuspension : public SimTK::Force::Custom::Implementation {
public:
    /// carriers: the body each wheel set (front to rear) rides on, moving
    /// along X (a platen's Slider, or Ground).
    CarSuspension(const CarBodies& bodies, const CarParams& car,
                  const std::array<SimTK::MobilizedBody, 4>& carriers);
    /// The wheel sets moved by `motion` (which outlives this element).
    CarSuspension(const CarBodies& bodies, const CarParams& car, const WheelsetMotion& motion);

    /// F1_i, the primary forces [N] (upward on the bogies) with the wheel
    /// sets at x, v; the state realized through Velocity.
    void primaryForces(const SimTK::State& state, const double* x, const double* v, double* F1) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return false; }

    /// The axle-box station of wheel set i on its bogie and the pivot of
    /// bogie j on the car body, in the body's frame [m].
    SimTK::Vec3 boxStation(int wheelset) const;
    SimTK::Vec3 pivotStation(int bogie) const;

private:
    /// Displacement and velocity along X of station p of body b from its rest position.
    void pointAlongX(const SimTK::State& state, int b, const SimTK::Vec3& p, double& x, double& v) const;

    /// Each wheel set's displacement and velocity along X.
    void wheelsetMotion(const SimTK::State& state, double* x, double* v) const;

    CarBodies m_bodies;
    CarParams m_car;
    std::optional<std::array<SimTK::MobilizedBody, 4>> m_carriers;
    const WheelsetMotion* m_motion = nullptr;
    std::array<double, 4> m_carrierRestX{};
};

}  // namespace vrths
