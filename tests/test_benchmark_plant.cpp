// The RTHS benchmark's control plant (actuator.model = benchmark, specimen =
// spring; docs/MODEL.md section 17) in the Eigen reference model against the
// benchmark's published transfer function, written out here with its
// constants (Silva et al. 2020, the benchmark's F1_input_file.m):
//   G_s = a1beta0 / (s^2 + beta1 s + beta2),  G_a = 1 / (s + a3),
//   G_e = 1 / (m_e s^2 + c_e s + k_e),  c_e = 2 zeta_e sqrt(k_e m_e),
//   G0 = G_a G_e / (1 + G_a G_e a2 s),  x / u = gain G_s G0 / (1 + G_s G0).
// The model's linear state-space matrices are read from its derivative
// (column i of A: dx/dt at the unit state e_i with u = 0; B: at x = 0 with
// u = 1: the derivative is linear without a force limit), and
// C (jw I - A)^-1 B, C picking the rod's displacement, is held against the
// formula at frequencies from 0.1 Hz to 200 Hz to 1e-9 relative. The same
// comparison with any one of the nine constants off by 1 % fails.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <cstdio>
#include <functional>
#include <vector>

#include "models/ReferenceModel.h"

namespace vrths {
namespace {

using Complex = std::complex<double>;

/// The benchmark's constants as its files print them.
struct Published {
    double a1beta0 = 2.1283e13, beta1 = 425, beta2 = 9.9976e4, a3 = 3.3, a2 = 4.2297e6, gain = 1.0261;
    double me = 29.13, ke = 1.19e6, zeta = 0.0097;
};

/// The benchmark's published G_plant(jw).
Complex publishedPlant(const Published& c, double w) {
    const Complex s(0, w);
    const double ce = 2 * c.zeta * std::sqrt(c.ke * c.me);
    const Complex Gs = c.a1beta0 / (s * s + c.beta1 * s + c.beta2);
    const Complex Ga = 1.0 / (s + c.a3);
    const Complex Ge = 1.0 / (c.me * s * s + ce * s + c.ke);
    const Complex G0 = Ga * Ge / (1.0 + Ga * Ge * c.a2 * s);
    return c.gain * Gs * G0 / (1.0 + Gs * G0);
}

/// x / u of the reference model at jw, from its linear state-space matrices.
Complex modelPlant(const PlantParams& plant, double w) {
    const ReferenceModel model(plant);
    const int n = model.size();
    Eigen::MatrixXd A(n, n);
    Eigen::VectorXd B(n), x = Eigen::VectorXd::Zero(n), dx(n);
    const double zero = 0, one = 1;
    for (int i = 0; i < n; ++i) {
        x.setZero();
        x[i] = 1;
        model.derivative(x, &zero, dx);
        A.col(i) = dx;
    }
    x.setZero();
    model.derivative(x, &one, dx);
    B = dx;
    const Eigen::MatrixXcd M = Complex(0, w) * Eigen::MatrixXcd::Identity(n, n) - A.cast<Complex>();
    const Eigen::VectorXcd X = M.partialPivLu().solve(B.cast<Complex>());
    return X[model.tableIndex(0)];
}

PlantParams benchmarkSpring() {
    PlantParams p;
    p.specimen = SpecimenKind::Spring;
    p.actuator = ActuatorModel::Benchmark;
    return p;
}

/// The largest |model - published| / |published| over the frequencies.
double worstError(const PlantParams& plant, const Published& c) {
    double worst = 0;
    for (double f : {0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0}) {
        const double w = 2 * M_PI * f;
        const Complex g = publishedPlant(c, w);
        worst = std::max(worst, std::abs(modelPlant(plant, w) - g) / std::abs(g));
    }
    return worst;
}

TEST(BenchmarkPlant, FrequencyResponseIsThePublishedTransferFunction) {
    const double error = worstError(benchmarkSpring(), Published{});
    std::printf("worst relative error of x/u: %.3g\n", error);
    EXPECT_LT(error, 1e-9);
}

TEST(BenchmarkPlant, FrequencyResponseFailsWithAnyConstantOffByOnePercent) {
    // Each of the model's constants moved by 1 % in turn: the comparison
    // above must see it.
    const std::vector<std::function<void(PlantParams&)>> moves{[](PlantParams& p) { p.benchmark.a1beta0 *= 1.01; },
                                                               [](PlantParams& p) { p.benchmark.beta1 *= 1.01; },
                                                               [](PlantParams& p) { p.benchmark.beta2 *= 1.01; },
                                                               [](PlantParams& p) { p.benchmark.a3 *= 1.01; },
                                                               [](PlantParams& p) { p.benchmark.a2 *= 1.01; },
                                                               [](PlantParams& p) { p.benchmark.gain *= 1.01; },
                                                               [](PlantParams& p) { p.spring.mass *= 1.01; },
                                                               [](PlantParams& p) { p.spring.stiffness *= 1.01; },
                                                               [](PlantParams& p) { p.spring.dampingRatio *= 1.01; }};
    for (size_t i = 0; i < moves.size(); ++i) {
        PlantParams p = benchmarkSpring();
        moves[i](p);
        EXPECT_GT(worstError(p, Published{}), 1e-6) << "constant " << i;
    }
}

TEST(BenchmarkPlant, ForceLimitClipsTheForceNotItsState) {
    // benchmark.force_limit clips the force on the rod; G_a's state runs on.
    PlantParams p = benchmarkSpring();
    p.benchmark.forceLimit = 100;
    const ReferenceModel model(p);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.size()), dx(model.size());
    const int r = model.tableIndex(0);
    x[r + 2] = 250;  // f beyond the limit
    const double u = 0;
    EXPECT_EQ(model.derivative(x, &u, dx), 1);
    EXPECT_DOUBLE_EQ(model.actuatorForce(x.data(), 0), 100);
    EXPECT_DOUBLE_EQ(dx[r + 1], 100 / p.spring.mass);
    EXPECT_DOUBLE_EQ(dx[r + 2], -p.benchmark.a3 * 250);
    EXPECT_TRUE(model.valveClamped(x.data(), 0, u));
}

TEST(BenchmarkPlant, Eq13TableHoldsTheSpringOnItsPlaten) {
    // specimen = spring on Eq. 13's table: m_t + m_e moves, k_e and c_e pull
    // it to the ground: x'' = (A_p p_L - k_e x - c_e v) / (m_t + m_e).
    PlantParams p;
    p.specimen = SpecimenKind::Spring;
    const ReferenceModel model(p);
    ASSERT_EQ(model.size(), 3);
    const double x[3] = {2e-3, 0.05, 1e5}, u = 2e-3;
    double dx[3];
    model.derivative(x, &u, dx);
    const double ce = 2 * 0.0097 * std::sqrt(1.19e6 * 29.13);
    const double expected =
        (p.table.pistonArea * 1e5 - 1.19e6 * 2e-3 - ce * 0.05) / (p.table.platenMass + 29.13);
    EXPECT_NEAR(dx[1], expected, 1e-12 * std::abs(expected));
}

}  // namespace
}  // namespace vrths
