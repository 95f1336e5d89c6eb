#pragma once
// SimbodyCar: the whole car's rigid bodies as Simbody mobilized bodies
// (docs/MODEL.md section 14) for the car's standard model
// (SimbodyCarStandardPlant) until it builds them from the description
// (SimbodySpecimen, the plant's bodies).
//
// Each of the car body (index 0), the front bogie (1) and the rear bogie (2)
// hangs from Ground by two mobilizers, in the order a textbook lists the
// freedoms: a Slider along Ground's X (bounce along the table axis: the car
// is recumbent, no gravity) carrying a massless frame, and a Pin about Z on
// it (pitch) carrying the rigid body's mass and pitch moment of inertia
// (Inertia(J): only its Z component acts). A body's longitudinal axis xi
// (forward) is its -Y axis, so with the pin angle theta a point at xi moves
// along X by z + xi sin(theta): theta is nose-up positive, as in
// models/Specimen.h. Rest positions: the bogies 1 m along X from the tables'
// platens, the body 2 m, the bogies at xi = +-l_c along -Y.
// The suspensions between them are one CarSuspension force element (forces/).

#include <Simbody.h>

#include <array>

#include "forces/CarSuspension.h"
#include "models/Parameters.h"

namespace vrths {

class SimbodyCar {
public:
    SimbodyCar(SimTK::SimbodyMatterSubsystem& matter, const CarParams& car);

    /// The pitching bodies and their rest positions, for CarSuspension.
    const CarBodies& bodies() const { return m_bodies; }
    /// q = [z_c, theta_c, z_t1, theta_t1, z_t2, theta_t2] (models/Specimen.h)
    /// and its first and second derivatives; the state realized through
    /// Velocity (q, u) and Acceleration (udot).
    void coordinates(const SimTK::State& state, double* q, double* u) const;
    void accelerations(const SimTK::State& state, double* udot) const;
    /// Sets q and its rate (a free-decay start).
    void setCoordinates(SimTK::State& state, const double* q, const double* u) const;

    static constexpr double kBogieLevel = 1.0;  ///< rest X of the bogies [m]
    static constexpr double kBodyLevel = 2.0;   ///< rest X of the car body [m]

private:
    std::array<SimTK::MobilizedBody::Slider, 3> m_bounce;
    std::array<SimTK::MobilizedBody::Pin, 3> m_pitch;
    CarBodies m_bodies;
};

}  // namespace vrths
