// The car as a Simbody multibody system (apps/engines/SimbodySpecimen.h,
// forces/SpecimenSuspension.h, built from the car's description) with its wheel sets held fixed, in free
// decay, against the linear description of models/Specimen.h: each undamped mode (dampers off) oscillates as
// phi cos(w t) at the mode's frequency; with the dampers on, a start in every coordinate follows the matrix
// exponential of the state matrix [[0, I], [-M^-1 K, -M^-1 C]]; and the decay of the body modes, fitted from
// the Simbody run, gives the damping ratio `vrths modes` reports.
#include <Simbody.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "SpecimenOracles.h"
#include "apps/engines/SimbodyBuild.h"
#include "apps/engines/SimbodySpecimen.h"
#include "forces/SpecimenSuspension.h"
#include "models/Specimen.h"

namespace vrths {
namespace {

SpecimenDescription carDescription(const CarParams& car) {
    PlantParams p;
    p.specimen = SpecimenKind::Car;
    p.car = car;
    p.tables = 4;
    return describeSpecimen(p);
}

/// Sets the specimen's q and its rate (the inverse of coordinates(): a free-decay start).
void setCoordinates(const SimbodySpecimen& specimen, SimTK::State& state, const double* q, const double* u) {
    int k = 0;
    for (int b = 0; b < specimen.numBodies(); ++b) {
        specimen.bounce(b).setOneQ(state, 0, q[k]);
        specimen.bounce(b).setOneU(state, 0, u[k++]);
        if (!specimen.pitches(b)) continue;
        specimen.body(b).setOneQ(state, 0, q[k]);  // a pitching body is its pin
        specimen.body(b).setOneU(state, 0, u[k++]);
    }
}

/// q(t) of the Simbody car on fixed wheel sets, from q0 at rest, at t = k dt, k = 0..steps.
std::vector<Eigen::VectorXd> simbodyFreeDecay(const CarParams& car, const Eigen::VectorXd& q0, double dt,
                                              int steps) {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    const SpecimenDescription d = carDescription(car);
    const SimbodySpecimen simCar(matter, d);
    SimTK::Force::Custom(
        forces, new SpecimenSuspension(simCar, d, std::vector<SimTK::MobilizedBody>(4, matter.Ground())));
    requireConsistentSimbody();
    SimTK::State state = system.realizeTopology();
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    setCoordinates(simCar, state, q0.data(), zero);
    SimTK::RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-10);
    integ.setAllowInterpolation(false);  // the state at each report time, integrated there
    integ.initialize(state);
    std::vector<Eigen::VectorXd> out;
    for (int k = 0; k <= steps; ++k) {
        // stepTo may return before the report time (the start of the continuous interval).
        while (integ.getTime() < k * dt - 1e-12) integ.stepTo(k * dt);
        Eigen::VectorXd q(6), u(6);
        simCar.coordinates(integ.getState(), q.data(), u.data());
        out.push_back(q);
    }
    return out;
}

double peakOf(const std::vector<Eigen::VectorXd>& x, int i) {
    double p = 0;
    for (const auto& v : x) p = std::max(p, std::abs(v[i]));
    return p;
}

TEST(CarPlant, UndampedModesOscillateAtTheirFrequencies) {
    CarParams car;
    car.primaryDamping = car.secondaryDamping = 0;  // the bogie modes are overdamped otherwise
    const double dt = 0.005;
    for (const SpecimenMode& mode : carModes(car)) {
        Eigen::VectorXd q0(6);
        for (int i = 0; i < 6; ++i) q0[i] = 1e-3 * mode.shape[size_t(i)];  // 1 mm at the largest point
        const double w = 2 * M_PI * mode.frequencyHz;
        const int steps = int(std::ceil(3.0 / mode.frequencyHz / dt));  // three periods
        const auto q = simbodyFreeDecay(car, q0, dt, std::min(steps, 2000));
        double err = 0;
        for (size_t k = 0; k < q.size(); ++k)
            err = std::max(err, (q[k] - q0 * std::cos(w * double(k) * dt)).cwiseAbs().maxCoeff());
        EXPECT_LT(err, 2e-5 * q0.cwiseAbs().maxCoeff()) << mode.label;
    }
}

TEST(CarPlant, DampedFreeDecayFollowsTheLinearDescription) {
    const CarParams car;  // the default car, its bogie modes overdamped
    const SpecimenMatrices m = test::carMatrices(car);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, 12);
    A.topRightCorner(6, 6).setIdentity();
    A.bottomLeftCorner(6, 6) = -m.M.inverse() * m.K;
    A.bottomRightCorner(6, 6) = -m.M.inverse() * m.C;
    const double dt = 0.01;
    const int steps = 300;
    Eigen::VectorXd q0(6);
    q0 << 1e-3, 0.5e-3 / car.halfBogieSpacing, -0.7e-3, 0.3e-3 / car.halfWheelbase, 0.4e-3,
        -0.6e-3 / car.halfWheelbase;
    const auto q = simbodyFreeDecay(car, q0, dt, steps);
    const Eigen::MatrixXd Phi = (A * dt).exp();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
    x.head(6) = q0;
    double err = 0;
    for (int k = 0; k <= steps; ++k) {
        err = std::max(err, (q[size_t(k)] - x.head(6)).cwiseAbs().maxCoeff());
        x = Phi * x;
    }
    EXPECT_LT(err, 1e-5 * q0.cwiseAbs().maxCoeff());
}

TEST(CarPlant, FittedDecayOfTheBodyModesIsTheirDampingRatio) {
    // From the body-bounce and body-pitch shapes the overdamped bogie part
    // dies within ~0.3 s; the body's motion is then the damped mode
    // exp(-sigma t) cos(w_d t): its zero crossings give w_d, the ratio of
    // successive peaks exp(-sigma T_d), so zeta = sigma / sqrt(sigma^2 + w_d^2).
    const CarParams car;
    for (const SpecimenMode& mode : carModes(car)) {
        if (mode.label != "body bounce" && mode.label != "body pitch") continue;
        const int c = mode.label == "body bounce" ? 0 : 1;
        Eigen::VectorXd q0(6);
        for (int i = 0; i < 6; ++i) q0[i] = 1e-3 * mode.shape[size_t(i)];
        const double dt = 1e-3;
        const auto q = simbodyFreeDecay(car, q0, dt, 6000);
        std::vector<double> crossings, peaks;
        for (size_t k = 1000; k + 1 < q.size(); ++k) {
            const double a = q[k - 1][c], b = q[k][c], n = q[k + 1][c];
            if ((a < 0) != (b < 0)) crossings.push_back((double(k) - 1 + a / (a - b)) * dt);
            if (std::abs(b) > std::abs(a) && std::abs(b) >= std::abs(n)) peaks.push_back(std::abs(b));
        }
        ASSERT_GE(crossings.size(), 5u) << mode.label;
        ASSERT_GE(peaks.size(), 4u) << mode.label;
        const double Td = 2 * (crossings[4] - crossings[0]) / 4;
        const double wd = 2 * M_PI / Td, sigma = std::log(peaks[0] / peaks[2]) / Td;
        const double zeta = sigma / std::sqrt(sigma * sigma + wd * wd);
        EXPECT_NEAR(zeta, mode.dampingRatio, 0.01 * mode.dampingRatio) << mode.label;
    }
}

TEST(CarPlant, SuspensionOnPlatensIsTheLinearDescriptionAndItsReactions) {
    // The car on four platens (Sliders from Ground, each a wheel set's
    // carrier) at a small displaced and moving state: q'' is M^-1 (K_w z_w +
    // C_w z_w' - K q - C q') to first order in the pitches, each wheel set's
    // force is k1 (z_w - E q) + c1 (z_w' - E q'), and each platen takes its
    // reaction -F (its own q'' = -F / m).
    const CarParams car;
    const SpecimenDescription d = carDescription(car);
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    std::vector<SimTK::MobilizedBody::Slider> platens;
    const double platenMass = 3000;
    for (int i = 0; i < 4; ++i)
        platens.emplace_back(
            matter.updGround(), SimTK::Transform(SimTK::Vec3(0, -d.wheelsets[size_t(i)].xi, 0)),
            SimTK::Body::Rigid(SimTK::MassProperties(platenMass, SimTK::Vec3(0), SimTK::UnitInertia(1))),
            SimTK::Transform());
    const SimbodySpecimen simCar(matter, d);
    auto* suspension =
        new SpecimenSuspension(simCar, d, std::vector<SimTK::MobilizedBody>(platens.begin(), platens.end()));
    SimTK::Force::Custom(forces, suspension);
    requireConsistentSimbody();
    SimTK::State state = system.realizeTopology();
    Eigen::VectorXd q(6), u(6);
    q << 1e-6, 2e-7, -1.5e-6, 3e-7, 0.8e-6, -4e-7;
    u << 2e-5, -1e-6, 3e-5, 2e-6, -1e-5, 1e-6;
    const Eigen::Vector4d zw(1e-6, -2e-6, 0.5e-6, 1.5e-6), zwd(-3e-5, 1e-5, 2e-5, -1e-5);
    setCoordinates(simCar, state, q.data(), u.data());
    for (int i = 0; i < 4; ++i) {
        platens[size_t(i)].setOneQ(state, 0, zw[i]);
        platens[size_t(i)].setOneU(state, 0, zwd[i]);
    }
    system.realize(state, SimTK::Stage::Acceleration);

    const SpecimenMatrices m = test::carMatrices(car);
    const Eigen::Matrix<double, 4, 6> E = test::carAxleBoxMap(car);
    const Eigen::VectorXd qdd = m.M.inverse() * (m.Kw * zw + m.Cw * zwd - m.K * q - m.C * u);
    Eigen::VectorXd a(6);
    simCar.accelerations(state, a.data());
    EXPECT_LT((a - qdd).cwiseAbs().maxCoeff(), 1e-6 * qdd.cwiseAbs().maxCoeff());

    const Eigen::Vector4d F1 = car.primaryStiffness * (zw - E * q) + car.primaryDamping * (zwd - E * u);
    Eigen::Vector4d F;
    suspension->wheelsetForces(state, zw.data(), zwd.data(), F.data());
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(F[i], F1[i], 1e-6 * F1.cwiseAbs().maxCoeff()) << i;
        EXPECT_NEAR(platens[size_t(i)].getOneUDot(state, 0), -F[i] / platenMass, 1e-12 * std::abs(F[i])) << i;
    }
}

}  // namespace
}  // namespace vrths
