// The custom force elements against Simbody's own: SuspensionChain (one pass
// over the sliders' q/u) must give the accelerations that Simbody's
// TwoPointLinearSpring + TwoPointLinearDamper give on the same bodies.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "forces/SuspensionChain.h"

using namespace SimTK;
using namespace vrths;

namespace {

/// Ground-X sliders at rest 1 m apart (a lower body at 0, then the masses),
/// with the suspensions as SuspensionChain or as Simbody's two-point elements.
struct Chain {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::vector<MobilizedBody::Slider> bodies;

    Chain(bool withLower, bool custom, const std::vector<double>& m, const std::vector<double>& k,
          const std::vector<double>& c) {
        if (withLower) bodies.emplace_back(matter.updGround(), Transform(), body(700), Transform());
        for (size_t i = 0; i < m.size(); ++i)
            bodies.emplace_back(matter.updGround(), Transform(Vec3(double(i + 1), 0, 0)), body(m[i]),
                                Transform());
        const size_t first = withLower ? 1 : 0;
        if (custom) {
            std::optional<MobilizedBody> lower;
            if (withLower) lower = bodies[0];
            Force::Custom(forces,
                          new SuspensionChain(lower, {bodies.begin() + long(first), bodies.end()}, k, c));
        } else {
            for (size_t b = 1; b < bodies.size(); ++b) {
                const size_t i = b - first;
                Force::TwoPointLinearSpring(forces, bodies[b - 1], Vec3(0), bodies[b], Vec3(0), k[i], 1.0);
                Force::TwoPointLinearDamper(forces, bodies[b - 1], Vec3(0), bodies[b], Vec3(0), c[i]);
            }
        }
    }
    static Body::Rigid body(double mass) {
        return Body::Rigid(MassProperties(mass, Vec3(0), UnitInertia(1)));
    }

    /// udot of every body and the potential energy at the given q, u.
    std::vector<double> accelerations(const std::vector<double>& q, const std::vector<double>& u,
                                      double* energy) {
        State s = system.realizeTopology();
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

TEST(Forces, SuspensionChainEqualsTwoPointSpringsAndDampers) {
    const std::vector<double> m{514, 4223.25, 300}, k{886000, 112500, 50000}, c{10000, 5000, 800};
    const std::vector<double> q{1e-3, -2e-3, 4e-3, 0.5e-3}, u{0.02, -0.05, 0.01, 0.03};
    for (bool withLower : {true, false}) {
        Chain simbody(withLower, false, m, k, c), chain(withLower, true, m, k, c);
        const size_t n = simbody.bodies.size();
        const std::vector<double> qs(q.begin(), q.begin() + long(n)), us(u.begin(), u.begin() + long(n));
        double e0 = 0, e1 = 0;
        const auto a0 = simbody.accelerations(qs, us, &e0), a1 = chain.accelerations(qs, us, &e1);
        for (size_t b = 0; b < n; ++b) {
            EXPECT_GT(std::abs(a0[b]), 1e-3) << b;  // every body is loaded
            EXPECT_NEAR(a1[b], a0[b], 1e-12 * std::abs(a0[b])) << "body " << b << " lower " << withLower;
        }
        EXPECT_NEAR(e1, e0, 1e-12 * e0) << withLower;
    }
}
