// The custom force element against Simbody's own: SpecimenSuspension (one
// pass over the sliders' q/u) must give the accelerations that Simbody's
// TwoPointLinearSpring + TwoPointLinearDamper give on the same bodies.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "forces/SpecimenSuspension.h"

using namespace SimTK;
using namespace vrths;

namespace {

/// A rigid body of the given mass on a slider (its inertia plays no part).
Body::Rigid body(double mass) { return Body::Rigid(MassProperties(mass, Vec3(0), UnitInertia(1))); }

/// The suspension of a chain's body i on the body below it (the wheel set
/// under body 0): stiffness k, damping c.
SpecimenElement chainElement(size_t i, double k, double c) {
    SpecimenElement e;
    e.upper.body = int(i);
    e.lower.body = int(i) - 1;
    e.lower.wheelset = i == 0 ? 0 : -1;
    e.stiffness = k;
    e.damping = c;
    return e;
}

/// The bodies of a description that only bounce, as SimbodySpecimen builds
/// them (apps/engines, not linked here): Sliders from Ground at rest 1 m apart.
struct BouncingBodies : SpecimenBodies {
    void add(const MobilizedBody::Slider& s, double restX) {
        m_bounce.push_back(s);
        m_body.push_back(s);
        m_pitches.push_back(0);
        m_restX.push_back(restX);
    }
};

/// The quarter vehicle's chain of masses m on a wheel set carried by a
/// platen (or by Ground), its suspensions as SpecimenSuspension or as
/// Simbody's two-point elements.
struct SpecimenChain {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::vector<MobilizedBody::Slider> bodies;  // the platen (when it carries), then the masses
    const SpecimenSuspension* suspension = nullptr;

    SpecimenChain(bool onPlaten, bool custom, const std::vector<double>& m, const std::vector<double>& k,
                  const std::vector<double>& c) {
        if (onPlaten) bodies.emplace_back(matter.updGround(), Transform(), body(700), Transform());
        const size_t first = onPlaten ? 1 : 0;
        SpecimenDescription d;
        d.kind = SpecimenKind::Quarter;
        d.wheelsets.push_back(SpecimenWheelset{});
        BouncingBodies simBodies;
        for (size_t i = 0; i < m.size(); ++i) {
            bodies.emplace_back(matter.updGround(), Transform(Vec3(double(i + 1), 0, 0)), body(m[i]),
                                Transform());
            simBodies.add(bodies.back(), double(i + 1));
            SpecimenBody b;
            b.mass = m[i];
            d.bodies.push_back(b);
            d.elements.push_back(chainElement(i, k[i], c[i]));
        }
        const MobilizedBody carrier = onPlaten ? MobilizedBody(bodies[0]) : MobilizedBody(matter.Ground());
        if (custom) {
            auto* s = new SpecimenSuspension(simBodies, d, {carrier});
            Force::Custom(forces, s);
            suspension = s;
            return;
        }
        for (size_t i = 0; i < m.size(); ++i) {
            const MobilizedBody& lower = i == 0 ? carrier : MobilizedBody(bodies[first + i - 1]);
            Force::TwoPointLinearSpring(forces, lower, Vec3(0), bodies[first + i], Vec3(0), k[i], 1.0);
            Force::TwoPointLinearDamper(forces, lower, Vec3(0), bodies[first + i], Vec3(0), c[i]);
        }
    }

    /// udot of every body and the potential energy at q, u (realized in `s`).
    std::vector<double> accelerations(State& s, const std::vector<double>& q, const std::vector<double>& u,
                                      double* energy) {
        s = system.realizeTopology();
        system.realizeModel(s);
        for (size_t b = 0; b < bodies.size(); ++b) {
            bodies[b].setOneQ(s, 0, q[b]);
            bodies[b].setOneU(s, 0, u[b]);
        }
        system.realize(s, Stage::Acceleration);
        *energy = system.calcPotentialEnergy(s);
        std::vector<double> a;
        for (const auto& b : bodies) a.push_back(b.getOneUDot(s, 0));
        return a;
    }
};

}  // namespace

TEST(Forces, SpecimenSuspensionOfTheChainEqualsTwoPointSpringsAndDampers) {
    // The wheel set's carrier is a platen's Slider (the plant) or Ground
    // (the wheel set held fixed, the modes' condition).
    const std::vector<double> m{514, 4223.25, 300}, k{886000, 112500, 50000}, c{10000, 5000, 800};
    const std::vector<double> q{1e-3, -2e-3, 4e-3, 0.5e-3}, u{0.02, -0.05, 0.01, 0.03};
    for (bool onPlaten : {true, false}) {
        SpecimenChain simbody(onPlaten, false, m, k, c), chain(onPlaten, true, m, k, c);
        const size_t n = simbody.bodies.size();
        const std::vector<double> qs(q.begin(), q.begin() + long(n)), us(u.begin(), u.begin() + long(n));
        double e0 = 0, e1 = 0;
        State s0, s1;
        const auto a0 = simbody.accelerations(s0, qs, us, &e0), a1 = chain.accelerations(s1, qs, us, &e1);
        for (size_t b = 0; b < n; ++b) {
            EXPECT_GT(std::abs(a0[b]), 1e-3) << b;  // every body is loaded
            EXPECT_NEAR(a1[b], a0[b], 1e-12 * std::abs(a0[b])) << "body " << b << " platen " << onPlaten;
        }
        EXPECT_NEAR(e1, e0, 1e-12 * e0) << onPlaten;
        // The wheel set's force: suspension 1's, upward on the first mass.
        const double xw = onPlaten ? qs[0] : 0.0, vw = onPlaten ? us[0] : 0.0;
        const size_t first = onPlaten ? 1 : 0;
        double F = 0;
        chain.suspension->wheelsetForces(s1, &xw, &vw, &F);
        EXPECT_NEAR(F, k[0] * (xw - qs[first]) + c[0] * (vw - us[first]), 1e-12 * std::abs(F));
        EXPECT_NEAR(
            F, m[0] * a1[first] + (k[1] * (qs[first] - qs[first + 1]) + c[1] * (us[first] - us[first + 1])),
            1e-9 * std::abs(F));
    }
}

TEST(Forces, SpecimenSuspensionOnAMovedWheelsetLeavesItsReactionToTheMotion) {
    // The standard model's case: no body carries the wheel set, a
    // WheelsetMotion moves it; the first suspension pushes the first mass
    // by F = k (x_w - x_0) + c (v_w - v_0), and wheelsetForces returns F for
    // the motion's owner (the bridge's load), the only other body seeing it.
    struct Track : WheelsetMotion {
        void wheelsets(const State&, double* x, double* v) const override { x[0] = 2e-3, v[0] = -0.04; }
    } track;
    const std::vector<double> m{514, 4223.25}, k{886000, 112500}, c{10000, 5000};
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    SpecimenDescription d;
    d.wheelsets.push_back(SpecimenWheelset{});
    BouncingBodies bodies;
    std::vector<MobilizedBody::Slider> sliders;
    for (size_t i = 0; i < m.size(); ++i) {
        sliders.emplace_back(matter.updGround(), Transform(Vec3(double(i + 1), 0, 0)), body(m[i]),
                             Transform());
        bodies.add(sliders.back(), double(i + 1));
        d.bodies.push_back(SpecimenBody{});
        d.elements.push_back(chainElement(i, k[i], c[i]));
    }
    auto* suspension = new SpecimenSuspension(bodies, d, track);
    Force::Custom(forces, suspension);
    State s = system.realizeTopology();
    system.realizeModel(s);
    const double q[2] = {1e-3, -1e-3}, u[2] = {0.01, 0.02};
    for (size_t i = 0; i < 2; ++i) {
        sliders[i].setOneQ(s, 0, q[i]);
        sliders[i].setOneU(s, 0, u[i]);
    }
    system.realize(s, Stage::Acceleration);
    const double F1 = k[0] * (2e-3 - q[0]) + c[0] * (-0.04 - u[0]);
    const double F2 = k[1] * (q[0] - q[1]) + c[1] * (u[0] - u[1]);
    EXPECT_NEAR(sliders[0].getOneUDot(s, 0), (F1 - F2) / m[0], 1e-12 * std::abs(F1 / m[0]));
    EXPECT_NEAR(sliders[1].getOneUDot(s, 0), F2 / m[1], 1e-12 * std::abs(F2 / m[1]));
    double F = 0;
    const double xw = 2e-3, vw = -0.04;
    suspension->wheelsetForces(s, &xw, &vw, &F);
    EXPECT_NEAR(F, F1, 1e-12 * std::abs(F1));
}
