#pragma once
// SpecimenSuspension: every spring-damper element of a specimen's
// description (models/Specimen.h: the quarter vehicle's chain, the car's
// primaries and secondaries, docs/MODEL.md sections 2 and 14.1) as one
// Simbody custom force element, between the specimen's bodies (built by
// apps/engines/SimbodySpecimen.h) and its wheel sets.
//
// Every body moves along Ground's X axis (the table axis: the specimen is
// recumbent, no gravity) on a Slider; a body that pitches turns about
// Ground's Z on a Pin on that Slider, its longitudinal axis xi (forward)
// along the body's -Y, so its point at xi moves along X by z + xi sin(theta)
// (theta nose-up positive). Each element acts along Ground's X between its
// two points, with D = (lower point's displacement along X from rest) -
// (upper point's), F = k D + c D': +F on the upper point, -F on the lower
// (a body point, or the body carrying the wheel set).
//
// Two paths, the same physics:
//   - a point on a body that pitches: through Simbody's kinematics (station
//     location and velocity in Ground, a force at the body station), so the
//     pitch enters through the rigid rotation, not a linear lever;
//   - a body that only bounces, and a wheel set's carrier: its Slider's q
//     and u are the point's displacement and velocity along X exactly, and
//     the force is a mobility force along the Slider (no station or
//     transform look-ups: the quarter vehicle's chain runs on this path).
// Wheel sets: either each carried by a body (`carriers`, one per wheel set:
// a platen's Slider along Ground's X from Ground, on which the wheel set is
// rigidly fixed, or Ground, which holds it fixed: the modes' condition), or
// moved by a WheelsetMotion (the standard model's track), in which case the
// reaction -F goes nowhere here: the motion's owner asks wheelsetForces for
// it and loads the bridge with it.
//
// No state of its own. The Sliders' q/u indices are looked up in
// realizeModel (the first stage that knows them).

#include <Simbody.h>

#include <vector>

#include "models/Specimen.h"

namespace vrths {

/// The Simbody bodies of a specimen, one per body of its description, in
/// its order (apps/engines/SimbodySpecimen builds them): each body's bounce
/// Slider along Ground's X from Ground, the mobilized body that carries its
/// mass (its Pin about Z when it pitches, else the Slider itself) and its
/// rest position along X [m].
class SpecimenBodies {
public:
    int numBodies() const { return int(m_bounce.size()); }
    const SimTK::MobilizedBody::Slider& bounce(int b) const { return m_bounce[size_t(b)]; }
    const SimTK::MobilizedBody& body(int b) const { return m_body[size_t(b)]; }
    bool pitches(int b) const { return m_pitches[size_t(b)] != 0; }
    double restX(int b) const { return m_restX[size_t(b)]; }

protected:
    std::vector<SimTK::MobilizedBody::Slider> m_bounce;
    std::vector<SimTK::MobilizedBody> m_body;
    std::vector<char> m_pitches;
    std::vector<double> m_restX;
};

/// The wheel sets' motion when no body carries them (the standard model's
/// track, forces/BridgeCoupling.h).
class WheelsetMotion {
public:
    virtual ~WheelsetMotion() = default;
    /// Each wheel set's displacement and velocity along X from rest [m, m/s],
    /// in the description's order; the state realized through Velocity.
    virtual void wheelsets(const SimTK::State& state, double* x, double* v) const = 0;
};

class SpecimenSuspension : public SimTK::Force::Custom::Implementation {
public:
    /// carriers: the body each wheel set rides on, one per wheel set of the
    /// description (a platen's Slider along Ground's X from Ground, or Ground).
    SpecimenSuspension(const SpecimenBodies& bodies, const SpecimenDescription& description,
                       std::vector<SimTK::MobilizedBody> carriers);
    /// The wheel sets moved by `motion` (which outlives this element).
    SpecimenSuspension(const SpecimenBodies& bodies, const SpecimenDescription& description,
                       const WheelsetMotion& motion);

    /// Per wheel set, the sum of the forces F [N] of the elements whose lower
    /// point is that wheel set (upward on the body above), with the wheel
    /// sets at x, v [m, m/s]; the state realized through Velocity.
    void wheelsetForces(const SimTK::State& state, const double* x, const double* v, double* F) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeModel(SimTK::State& state) const override;

private:
    /// One end of an element: wheel set `wheelset` (>= 0), or a body point:
    /// on the Slider path (slider >= 0, an index of m_sliders) or the
    /// station path (a point of the pitching body `body` at `station`).
    struct End {
        int wheelset = -1;
        int slider = -1;
        SimTK::MobilizedBody body;
        SimTK::Vec3 station{0};
        double restX = 0;
    };
    struct Element {
        End upper, lower;
        double k = 0, c = 0;  // [N/m, N*s/m]
    };

    void build(const SpecimenBodies& bodies, const SpecimenDescription& description);
    /// The index in m_sliders of b, added if new.
    int sliderOf(const SimTK::MobilizedBody& b);
    /// Calls f(element, D, D') for every element (D, D' along X as in the
    /// header comment), the wheel sets at wx, wv [m, m/s], and then only for
    /// the elements whose lower point is a wheel set; wx = nullptr: for
    /// every element, the wheel sets where their carriers or the motion put
    /// them (into m_x, m_v).
    template <class F>
    void forEachElement(const SimTK::State& state, const double* wx, const double* wv, F&& f) const;

    std::vector<Element> m_elements;
    std::vector<SimTK::MobilizedBody> m_sliders;  // the Slider path's bodies (and carriers)
    std::vector<int> m_carrierSlider;  // per wheel set: its carrier's index in m_sliders, -1 Ground
    const WheelsetMotion* m_motion = nullptr;
    int m_wheelsets = 0;
    mutable SimTK::SubsystemIndex m_matter;
    mutable std::vector<int> m_q, m_u;     // per slider: its q and u index in the matter subsystem
    mutable std::vector<double> m_x, m_v;  // scratch: the wheel sets' motion of one evaluation
};

}  // namespace vrths
