// The car's description and modes (models/Specimen.h, docs/MODEL.md section
// 14) against results derived here by hand: the rigid motions of the car on
// its wheel sets, the exact 2-DOF and 1-DOF blocks the symmetric car splits
// into (their closed-form frequencies and their damped roots, from the
// characteristic polynomials written below), the limits those blocks tend
// to, and the frequencies Zeng et al. 2014 publish for the default car.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <map>

#include "SpecimenOracles.h"
#include "models/Specimen.h"

namespace vrths {
namespace {

constexpr double kTwoPi = 6.283185307179586;

/// The undamped frequencies [Hz] of a 2-DOF chain: m1 on k_a above m2 on
/// k_b to the fixed ground: w^2 = (a -+ sqrt(a^2 - 4 b)) / 2 with
/// a = k_a/m1 + (k_a + k_b)/m2, b = k_a k_b / (m1 m2).
std::pair<double, double> chainFrequencies(double m1, double m2, double ka, double kb) {
    const double a = ka / m1 + (ka + kb) / m2, b = ka * kb / (m1 * m2);
    const double r = std::sqrt(a * a - 4 * b);
    return {std::sqrt((a - r) / 2) / kTwoPi, std::sqrt((a + r) / 2) / kTwoPi};
}

/// The damping ratios of that chain's two modes with dampers c_a, c_b: the
/// roots of det(l^2 M + l C + K) = 0, the quartic
///   m1 m2 l^4 + (m1 (ca + cb) + m2 ca) l^3 + (m1 (ka + kb) + m2 ka + ca cb) l^2
///   + (ca kb + cb ka) l + ka kb = 0,
/// found as the eigenvalues of its companion matrix; the slower mode's roots
/// are the two of smaller modulus (the body's and the bogie's frequencies
/// are far apart). A complex pair gives -Re/|l|, two real roots
/// -(l1 + l2) / (2 sqrt(l1 l2)).
std::pair<double, double> chainDampingRatios(double m1, double m2, double ka, double kb, double ca,
                                             double cb) {
    const double c4 = m1 * m2, c3 = m1 * (ca + cb) + m2 * ca, c2 = m1 * (ka + kb) + m2 * ka + ca * cb,
                 c1 = ca * kb + cb * ka, c0 = ka * kb;
    Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
    companion(0, 0) = -c3 / c4, companion(0, 1) = -c2 / c4, companion(0, 2) = -c1 / c4,
                 companion(0, 3) = -c0 / c4;
    companion(1, 0) = companion(2, 1) = companion(3, 2) = 1;
    Eigen::Vector4cd roots = Eigen::EigenSolver<Eigen::Matrix4d>(companion).eigenvalues();
    std::vector<std::complex<double>> r(roots.data(), roots.data() + 4);
    std::sort(r.begin(), r.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
    const auto ratio = [](std::complex<double> l1, std::complex<double> l2) {
        if (std::abs(l1.imag()) > 1e-9 * std::abs(l1)) return -l1.real() / std::abs(l1);
        return -(l1.real() + l2.real()) / (2 * std::sqrt(l1.real() * l2.real()));
    };
    return {ratio(r[0], r[1]), ratio(r[2], r[3])};
}

std::map<std::string, SpecimenMode> byLabel(const std::vector<SpecimenMode>& modes) {
    std::map<std::string, SpecimenMode> m;
    for (const auto& mode : modes) m[mode.label] = mode;
    return m;
}

TEST(CarModes, MatricesMoveTheRigidCarOnItsWheelSets) {
    // With the wheel sets displaced as a rigid line z_w = h + alpha xi_w, the
    // static solution of K q = K_w z_w is the whole car moving with them:
    // every body at h + alpha xi, pitched by alpha (no suspension deflects).
    const CarParams car;
    const SpecimenMatrices m = test::carMatrices(car);
    const double lc = car.halfBogieSpacing, lt = car.halfWheelbase;
    const double xi[4] = {lc + lt, lc - lt, -lc + lt, -lc - lt};
    for (const auto& [h, alpha] : {std::pair{1e-3, 0.0}, std::pair{0.0, 2e-4}, std::pair{-5e-4, 1e-4}}) {
        Eigen::Vector4d zw;
        for (int i = 0; i < 4; ++i) zw[i] = h + alpha * xi[i];
        const Eigen::VectorXd q = m.K.ldlt().solve(m.Kw * zw);
        const double expected[6] = {h, alpha, h + alpha * lc, alpha, h - alpha * lc, alpha};
        for (int i = 0; i < 6; ++i) EXPECT_NEAR(q[i], expected[i], 1e-12) << i;
    }
    EXPECT_LT((m.K - m.K.transpose()).norm(), 1e-9 * m.K.norm());
    EXPECT_LT((m.C - m.C.transpose()).norm(), 1e-9 * m.C.norm());
    // The entries of docs/MODEL.md 14.1, one by one where they are not zero.
    const double k1 = car.primaryStiffness, k2 = car.secondaryStiffness;
    EXPECT_DOUBLE_EQ(m.K(0, 0), 2 * k2);
    EXPECT_DOUBLE_EQ(m.K(1, 1), 2 * k2 * lc * lc);
    EXPECT_DOUBLE_EQ(m.K(1, 2), -k2 * lc);
    EXPECT_DOUBLE_EQ(m.K(1, 4), k2 * lc);
    EXPECT_DOUBLE_EQ(m.K(2, 2), 2 * k1 + k2);
    EXPECT_DOUBLE_EQ(m.K(3, 3), 2 * k1 * lt * lt);
    EXPECT_DOUBLE_EQ(m.Kw(3, 0), k1 * lt);
    EXPECT_DOUBLE_EQ(m.Kw(3, 1), -k1 * lt);
    EXPECT_DOUBLE_EQ(m.Cw(5, 3), -car.primaryDamping * lt);
}

TEST(CarModes, DefaultCarEqualsTheExactBlocksAndThePublishedFrequencies) {
    const CarParams car;
    const auto modes = byLabel(carModes(car));
    ASSERT_EQ(modes.size(), 6u);
    const double mc = car.bodyMass, Jc = car.bodyPitchInertia, mt = car.bogieMass, Jt = car.bogiePitchInertia;
    const double k1 = car.primaryStiffness, k2 = car.secondaryStiffness, c1 = car.primaryDamping,
                 c2 = car.secondaryDamping, lc = car.halfBogieSpacing, lt = car.halfWheelbase;
    // In-phase bounce: m_c/2 on k2 above a bogie m_t on 2 k1.
    const auto [fS1, fS2] = chainFrequencies(mc / 2, mt, k2, 2 * k1);
    // Body pitch with the bogies in anti-phase: J_c/(2 l_c^2) on k2 above m_t on 2 k1.
    const auto [fA1, fA2] = chainFrequencies(Jc / (2 * lc * lc), mt, k2, 2 * k1);
    // Bogie pitch: J_t on 2 k1 l_t^2, each bogie alone (both modes).
    const double fP = std::sqrt(2 * k1 * lt * lt / Jt) / kTwoPi;
    EXPECT_NEAR(modes.at("body bounce").frequencyHz, fS1, 1e-9 * fS1);
    EXPECT_NEAR(modes.at("bogie bounce, in phase").frequencyHz, fS2, 1e-9 * fS2);
    EXPECT_NEAR(modes.at("body pitch").frequencyHz, fA1, 1e-9 * fA1);
    EXPECT_NEAR(modes.at("bogie bounce, anti-phase").frequencyHz, fA2, 1e-9 * fA2);
    EXPECT_NEAR(modes.at("bogie pitch, in phase").frequencyHz, fP, 1e-9 * fP);
    EXPECT_NEAR(modes.at("bogie pitch, anti-phase").frequencyHz, fP, 1e-9 * fP);

    // Damping: the same chains with c2 above 2 c1; bogie pitch 2 c1 l_t^2.
    const auto [zS1, zS2] = chainDampingRatios(mc / 2, mt, k2, 2 * k1, c2, 2 * c1);
    const auto [zA1, zA2] = chainDampingRatios(Jc / (2 * lc * lc), mt, k2, 2 * k1, c2, 2 * c1);
    const double zP = c1 * lt / std::sqrt(2 * k1 * Jt);
    EXPECT_NEAR(modes.at("body bounce").dampingRatio, zS1, 1e-8);
    EXPECT_NEAR(modes.at("bogie bounce, in phase").dampingRatio, zS2, 1e-8);
    EXPECT_NEAR(modes.at("body pitch").dampingRatio, zA1, 1e-8);
    EXPECT_NEAR(modes.at("bogie bounce, anti-phase").dampingRatio, zA2, 1e-8);
    EXPECT_NEAR(modes.at("bogie pitch, in phase").dampingRatio, zP, 1e-8);
    EXPECT_NEAR(modes.at("bogie pitch, anti-phase").dampingRatio, zP, 1e-8);
    // This car's dampers make every bogie mode overdamped (docs/MODEL.md 14.2).
    for (const auto& [label, mode] : modes) EXPECT_EQ(mode.overdamped, label.rfind("bogie", 0) == 0) << label;

    // Zeng et al. 2014, Table 1, trailer car: 0.75, 0.84, 6.00, 7.10 Hz, printed to 2 decimals.
    // Within 1 %: body pitch is 0.8347 Hz, which rounds to 0.83 (the paper's
    // 0.84 is what the bogies-massless series limit, 0.8365 Hz, rounds to;
    // docs/MODEL.md 14.4); the other three agree to the printed digits.
    for (const auto& [label, mode] : modes) {
        EXPECT_NEAR(mode.frequencyHz, publishedCarFrequencyHz(label), 0.01 * publishedCarFrequencyHz(label))
            << label;
        if (label != "body pitch")
            EXPECT_NEAR(mode.frequencyHz, publishedCarFrequencyHz(label), 0.005) << label;
    }
    EXPECT_DOUBLE_EQ(publishedCarFrequencyHz("body pitch"), 0.84);
}

TEST(CarModes, ShapesAreTheBlocksOwnVectorsScaledAtTheSuspensionPoints) {
    const CarParams car;
    const auto modes = byLabel(carModes(car));
    const double lt = car.halfWheelbase, lc = car.halfBogieSpacing;
    // Bogie pitch: one bogie's rotation only, 1 at the axle box (theta = 1/l_t).
    const std::vector<double> in{0, 0, 0, 1 / lt, 0, 1 / lt}, anti{0, 0, 0, 1 / lt, 0, -1 / lt};
    for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(modes.at("bogie pitch, in phase").shape[size_t(i)], in[size_t(i)], 1e-9);
        EXPECT_NEAR(modes.at("bogie pitch, anti-phase").shape[size_t(i)], anti[size_t(i)], 1e-9);
    }
    // Body bounce: the body 1, both bogies the same share of it, no pitch;
    // from the chain's first mode: x_t/x_c = 1 - (m_c/2) w^2 / k2.
    const SpecimenMode& b = modes.at("body bounce");
    const double w = kTwoPi * b.frequencyHz;
    const double share = 1 - car.bodyMass / 2 * w * w / car.secondaryStiffness;
    EXPECT_NEAR(b.shape[0], 1, 1e-12);
    EXPECT_NEAR(b.shape[2], share, 1e-9);
    EXPECT_NEAR(b.shape[4], share, 1e-9);
    EXPECT_NEAR(b.shape[1], 0, 1e-12);
    // Body pitch: the pivot moves 1 (theta_c = 1/l_c), the bogies +-share.
    const SpecimenMode& p = modes.at("body pitch");
    const double wp = kTwoPi * p.frequencyHz;
    const double pshare = 1 - car.bodyPitchInertia / (2 * lc * lc) * wp * wp / car.secondaryStiffness;
    EXPECT_NEAR(p.shape[1], 1 / lc, 1e-12);
    EXPECT_NEAR(p.shape[2], pshare, 1e-9);
    EXPECT_NEAR(p.shape[4], -pshare, 1e-9);
}

TEST(CarModes, BlocksTendToTheirLimits) {
    // Light bogies: the body rides on k2 in series with 2 k1 per bogie.
    CarParams light;
    light.bogieMass = 1e-3 * light.bogieMass;
    const double kSeries = light.secondaryStiffness * 2 * light.primaryStiffness /
                           (light.secondaryStiffness + 2 * light.primaryStiffness);
    const auto l = byLabel(carModes(light));
    const double fSeries = std::sqrt(2 * kSeries / light.bodyMass) / kTwoPi;
    EXPECT_NEAR(l.at("body bounce").frequencyHz, fSeries, 1e-4 * fSeries);
    const double fPitchSeries =
        std::sqrt(2 * kSeries * light.halfBogieSpacing * light.halfBogieSpacing / light.bodyPitchInertia) /
        kTwoPi;
    EXPECT_NEAR(l.at("body pitch").frequencyHz, fPitchSeries, 1e-4 * fPitchSeries);
    // A heavy body: each bogie bounces on 2 k1 + k2 against a fixed body.
    CarParams heavy;
    heavy.bodyMass *= 1e6;
    heavy.bodyPitchInertia *= 1e6;
    const auto h = byLabel(carModes(heavy));
    const double fBogie =
        std::sqrt((2 * heavy.primaryStiffness + heavy.secondaryStiffness) / heavy.bogieMass) / kTwoPi;
    EXPECT_NEAR(h.at("bogie bounce, in phase").frequencyHz, fBogie, 1e-5 * fBogie);
    EXPECT_NEAR(h.at("bogie bounce, anti-phase").frequencyHz, fBogie, 1e-5 * fBogie);
    // The default car lies between its bounds: body bounce below the
    // bogies-fixed sqrt(2 k2/m_c), above the series value.
    const CarParams car;
    const auto d = byLabel(carModes(car));
    EXPECT_LT(d.at("body bounce").frequencyHz, std::sqrt(2 * car.secondaryStiffness / car.bodyMass) / kTwoPi);
}

TEST(CarModes, UndampedCarHasZeroDampingAndTheOrderOfASoftBogie) {
    // Labels come from shapes, not ranks: with the S300's values the bogie
    // pitch lies below the bogie bounce (docs/MODEL.md 14.4).
    CarParams s300;
    s300.bodyMass = 41750, s300.bodyPitchInertia = 2.08e6, s300.bogieMass = 3040,
    s300.bogiePitchInertia = 3930;
    s300.wheelsetMass = 1780, s300.primaryStiffness = 1.18e6, s300.primaryDamping = 0;
    s300.secondaryStiffness = 5.3e5, s300.secondaryDamping = 0, s300.halfBogieSpacing = 8.75;
    const auto modes = carModes(s300);
    ASSERT_EQ(modes.size(), 6u);
    EXPECT_EQ(modes[2].label.rfind("bogie pitch", 0), 0u) << modes[2].label;
    EXPECT_EQ(modes[4].label.rfind("bogie bounce", 0), 0u) << modes[4].label;
    for (const auto& m : modes) {
        EXPECT_NEAR(m.dampingRatio, 0.0, 1e-12) << m.label;
        EXPECT_FALSE(m.overdamped);
    }
    const double fP = std::sqrt(2 * s300.primaryStiffness * 1.25 * 1.25 / s300.bogiePitchInertia) / kTwoPi;
    EXPECT_NEAR(modes[2].frequencyHz, fP, 1e-9 * fP);
}

TEST(QuarterModes, Tab1ChainIsTheTwoDofChain) {
    const VehicleParams v;  // Tab. 1: bogie 514 kg on 886 kN/m, car body 4223.25 kg on 112.5 kN/m
    const auto modes = quarterModes(v);
    ASSERT_EQ(modes.size(), 2u);
    const auto [f1, f2] = chainFrequencies(v.masses[1], v.masses[0], v.stiffnesses[1], v.stiffnesses[0]);
    EXPECT_EQ(modes[0].label, "carbody bounce");
    EXPECT_EQ(modes[1].label, "bogie bounce");
    EXPECT_NEAR(modes[0].frequencyHz, f1, 1e-9 * f1);
    EXPECT_NEAR(modes[1].frequencyHz, f2, 1e-9 * f2);
    // The platen-locked values the plant tests pin (0.773, 7.020 Hz).
    EXPECT_NEAR(modes[0].frequencyHz, 0.773, 5e-4);
    EXPECT_NEAR(modes[1].frequencyHz, 7.020, 5e-4);
    const auto [z1, z2] = chainDampingRatios(v.masses[1], v.masses[0], v.stiffnesses[1], v.stiffnesses[0],
                                             v.dampings[1], v.dampings[0]);
    EXPECT_NEAR(modes[0].dampingRatio, z1, 1e-8);
    EXPECT_NEAR(modes[1].dampingRatio, z2, 1e-8);
    EXPECT_FALSE(modes[0].overdamped || modes[1].overdamped);
    // Shape order [bogie, car body], the car body's 1.
    EXPECT_NEAR(modes[0].shape[1], 1.0, 1e-12);
}

TEST(CarGeometry, WheelSetsAndTables) {
    const CarParams car;
    const std::vector<double> d = carAxleOffsets(car);
    ASSERT_EQ(d.size(), 4u);
    EXPECT_DOUBLE_EQ(d[1], 2 * car.halfWheelbase);
    EXPECT_DOUBLE_EQ(d[2], 2 * car.halfBogieSpacing);
    EXPECT_DOUBLE_EQ(d[3], 2 * car.halfBogieSpacing + 2 * car.halfWheelbase);
    // 4 tables: one per wheel set; 2: one per bogie; 1: all four.
    const std::map<int, std::vector<std::vector<int>>> on{
        {4, {{0}, {1}, {2}, {3}}}, {2, {{0, 1}, {2, 3}}}, {1, {{0, 1, 2, 3}}}};
    for (const auto& [tables, wheelsets] : on) {
        PlantParams plant;
        plant.specimen = SpecimenKind::Car;
        plant.tables = tables;
        const SpecimenDescription d = describeSpecimen(plant);
        for (int j = 0; j < tables; ++j) EXPECT_EQ(d.wheelsetsOnTable(j), wheelsets[size_t(j)]) << tables;
    }
}

/// The description's matrices, assembled element by element, equal the
/// car's and the chain's matrices written out by their own maps (E^T E,
/// S^T S; the chain's tridiagonal), and its bookkeeping is the car's:
/// the axle offsets, the static load per axle.
TEST(SpecimenDescription, ItsMatricesAreTheCarsAndTheChainsWrittenOut) {
    CarParams car;
    car.halfBogieSpacing = 9.1;  // not the defaults: every lever must be the right one
    car.bogiePitchInertia = 2500;
    for (int tables : {1, 2, 4}) {
        PlantParams plant;
        plant.specimen = SpecimenKind::Car;
        plant.car = car;
        plant.tables = tables;
        const SpecimenDescription d = describeSpecimen(plant);
        ASSERT_EQ(d.numCoordinates(), 6);
        ASSERT_EQ(d.numWheelsets(), 4);
        const SpecimenMatrices a = specimenMatrices(d), b = test::carMatrices(car);
        for (const auto& [x, y] :
             {std::pair{&a.M, &b.M}, {&a.K, &b.K}, {&a.C, &b.C}, {&a.Kw, &b.Kw}, {&a.Cw, &b.Cw}})
            EXPECT_LT((*x - *y).norm(), 1e-12 * y->norm());
        EXPECT_EQ(d.wheelsets[3].offset, 2 * 9.1 + 2 * car.halfWheelbase);
        EXPECT_DOUBLE_EQ(d.wheelsets[2].weight * 9.81, car.axleWeight(9.81));
        EXPECT_EQ(a.lever, b.lever);
    }
    PlantParams quarter;  // Tab. 1's chain, and a three-mass one
    for (const auto& masses :
         {std::vector<double>{514.0, 4223.25}, std::vector<double>{300.0, 500.0, 4000.0}}) {
        quarter.vehicle.masses = masses;
        quarter.vehicle.stiffnesses.resize(masses.size(), 2e5);
        quarter.vehicle.dampings.resize(masses.size(), 3e3);
        const SpecimenDescription d = describeSpecimen(quarter);
        const SpecimenMatrices a = specimenMatrices(d), b = test::quarterMatrices(quarter.vehicle);
        for (const auto& [x, y] :
             {std::pair{&a.M, &b.M}, {&a.K, &b.K}, {&a.C, &b.C}, {&a.Kw, &b.Kw}, {&a.Cw, &b.Cw}})
            EXPECT_EQ(*x, *y);
        EXPECT_EQ(a.coordinates, b.coordinates);
        double total = quarter.vehicle.wheelMass;
        for (double m : masses) total += m;
        EXPECT_EQ(d.wheelsets[0].weight, total);
        EXPECT_EQ(d.wheelsetsOnTable(0), std::vector<int>{0});
    }
    PlantParams bare;
    bare.specimen = SpecimenKind::Off;
    EXPECT_EQ(describeSpecimen(bare).numCoordinates(), 0);
    EXPECT_EQ(describeSpecimen(bare).numWheelsets(), 0);
}

}  // namespace
}  // namespace vrths
