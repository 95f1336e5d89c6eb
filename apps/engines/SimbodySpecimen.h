#pragma once
// SimbodySpecimen: the rigid bodies of any specimen description
// (models/Specimen.h: the quarter vehicle's chain, the car's body and
// bogies) as Simbody mobilized bodies, shared by the plant on its tables
// (SimbodyPlant) and the standard model (the Simbody standard plant).
//
// Each body hangs from Ground by the freedoms it has (the mobilizers and the
// geometry of SpecimenBodies, forces/SpecimenSuspension.h: a Slider along
// Ground's X, a Pin about Z on it only for a body that pitches). The body's
// mass sits on the last mobilizer: on the Pin (mass and pitch moment of
// inertia, Inertia(J): only its Z component acts; the Slider then carries a
// massless frame), or on the Slider of a body that only bounces (a point
// mass; the unit inertia keeps the mass properties valid). Rest positions:
// a body of level n at X = n m (the quarter's masses 1 m apart above the
// platen at 0; the car's bogies at 1 m, its body at 2 m), Y = -xi of its
// centre.
// The elements between them are one SpecimenSuspension force element (forces/).

#include <Simbody.h>

#include "forces/SpecimenSuspension.h"
#include "models/Specimen.h"

namespace vrths {

class SimbodySpecimen : public SpecimenBodies {
public:
    SimbodySpecimen(SimTK::SimbodyMatterSubsystem& matter, const SpecimenDescription& description);

    /// The description's coordinates: each body's bounce z [m] then, when it
    /// pitches, its pitch theta [rad].
    int numCoordinates() const { return m_coordinates; }
    /// q and its rate in the description's order; the state realized
    /// through Velocity.
    void coordinates(const SimTK::State& state, double* q, double* u) const;
    /// q'' in the description's order; the state realized through Acceleration.
    void accelerations(const SimTK::State& state, double* udot) const;

private:
    std::vector<SimTK::MobilizedBody::Pin> m_pitch;  // empty handles for the bodies that only bounce
    int m_coordinates = 0;
};

}  // namespace vrths
