// The one Eigen reference model (models/ReferenceModel) of any specimen on
// its tables against the matrices' form of the same equations, written here
// from specimenMatrices (a code of its own, tested against the car's and the
// chain's own matrices in test_car_modes.cpp): at a random state
//   q''   = M^-1 (K_w z_w + C_w z_w' - K q - C q'), z_w = its table's platen
//   F_w   = k_w z_w + c_w z_w' - (K_w^T q + C_w^T q')_w  (the element above wheel set w)
//   x_j'' = (A_p p_L,j - sum over table j's wheel sets of F_w) / (m_t + n_j m_w)
//   p_L,j' = Eq. 13 (docs/MODEL.md section 2)
// for the car on 2 tables and a chain of 3 masses; and the same comparison
// with one element's stiffness off by 1 % fails.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "models/ReferenceModel.h"
#include "models/Specimen.h"

namespace vrths {
namespace {

/// dx/dt of the reference model's state (layout in ReferenceModel.h) from
/// the matrices of d, the tables of `plant`.
Eigen::VectorXd matricesDerivative(const PlantParams& plant, const SpecimenDescription& d,
                                   const Eigen::VectorXd& x, const std::vector<double>& u) {
    const SpecimenMatrices m = specimenMatrices(d);
    const int n = d.numCoordinates(), W = d.numWheelsets(), T = plant.numTables();
    const Eigen::VectorXd q = x.head(n), qd = x.segment(n, n);
    Eigen::VectorXd zw(W), vw(W), kw = Eigen::VectorXd::Zero(W), cw = Eigen::VectorXd::Zero(W);
    for (int w = 0; w < W; ++w) {
        zw[w] = x[2 * n + 3 * d.wheelsets[size_t(w)].table];
        vw[w] = x[2 * n + 3 * d.wheelsets[size_t(w)].table + 1];
    }
    for (const SpecimenElement& e : d.elements)
        if (e.lower.onWheelset()) kw[e.lower.wheelset] += e.stiffness, cw[e.lower.wheelset] += e.damping;
    Eigen::VectorXd dx(2 * n + 3 * T);
    dx.head(n) = qd;
    dx.segment(n, n) = m.M.ldlt().solve(m.Kw * zw + m.Cw * vw - m.K * q - m.C * qd);
    const Eigen::VectorXd Fw =
        kw.cwiseProduct(zw) + cw.cwiseProduct(vw) - m.Kw.transpose() * q - m.Cw.transpose() * qd;
    for (int j = 0; j < T; ++j) {
        const TableParams& t = plant.tableParams(j);
        const int p = 2 * n + 3 * j;
        double mass = t.platenMass, force = t.pistonArea * x[p + 2];
        for (int w = 0; w < W; ++w)
            if (d.wheelsets[size_t(w)].table == j) mass += d.wheelsets[size_t(w)].mass, force -= Fw[w];
        const double e = u[size_t(j)] - x[p], c = 4 * t.bulkModulus / t.volume;
        const double arg = (t.supplyPressure - (e > 0 ? 1.0 : -1.0) * x[p + 2]) / t.oilDensity;
        dx[p] = x[p + 1];
        dx[p + 1] = force / mass;
        dx[p + 2] = -c * (t.pistonArea * x[p + 1] + t.leakage * x[p + 2]) +
                    c * t.valveGain * t.kp * e * std::sqrt(arg);
    }
    return dx;
}

/// The largest difference of a and b over each block (q', q'', the tables'
/// v, a, p_L') relative to that block's peak in b.
double worstBlockError(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int n) {
    double worst = 0;
    const auto block = [&](const std::vector<int>& rows) {
        double d = 0, peak = 0;
        for (int r : rows) d = std::max(d, std::abs(a[r] - b[r])), peak = std::max(peak, std::abs(b[r]));
        worst = std::max(worst, d / peak);
    };
    std::vector<int> qd, qdd;
    for (int i = 0; i < n; ++i) qd.push_back(i), qdd.push_back(n + i);
    block(qd);
    block(qdd);
    for (int c = 0; c < 3; ++c) {
        std::vector<int> rows;
        for (int p = 2 * n + c; p < int(a.size()); p += 3) rows.push_back(p);
        block(rows);
    }
    return worst;
}

/// The model's and the matrices' derivatives at a random state, relative
/// error of the worst block; `perturbed` the description the matrices use.
double compareAtRandomState(const PlantParams& plant, const SpecimenDescription& perturbed, unsigned seed) {
    const ReferenceModel model(plant);
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const int n = model.numCoordinates(), T = model.numTables();
    Eigen::VectorXd x(model.size()), dx(model.size());
    for (int i = 0; i < n; ++i) x[i] = 1e-3 * unit(gen), x[n + i] = 1e-2 * unit(gen);
    std::vector<double> u(static_cast<size_t>(T));
    for (int j = 0; j < T; ++j) {
        const int p = model.tableIndex(j);
        x[p] = 1e-3 * unit(gen), x[p + 1] = 1e-2 * unit(gen);
        x[p + 2] = 0.3 * plant.tableParams(j).supplyPressure * unit(gen);
        u[size_t(j)] = 1e-3 * unit(gen);
    }
    EXPECT_EQ(model.derivative(x, u.data(), dx), 0);  // |p_L| < p_s: no clamp
    return worstBlockError(dx, matricesDerivative(plant, perturbed, x, u), n);
}

/// The description with element `name`'s stiffness scaled.
SpecimenDescription withStiffness(SpecimenDescription d, const std::string& name, double factor) {
    for (SpecimenElement& e : d.elements)
        if (e.name == name) e.stiffness *= factor;
    return d;
}

}  // namespace

TEST(ReferenceModel, CarOnTwoTablesAndAThreeMassChainAreTheMatricesForm) {
    PlantParams car;
    car.specimen = SpecimenKind::Car;
    car.tables = 2;
    PlantParams chain;
    chain.specimen = SpecimenKind::Quarter;
    chain.vehicle.masses = {900, 700, 5000};
    chain.vehicle.stiffnesses = {2e6, 8e5, 3e5};
    chain.vehicle.dampings = {2e4, 6e3, 9e3};
    chain.vehicle.wheelMass = 300;
    for (const auto& [plant, element] : {std::pair{car, "primary_3"}, std::pair{chain, "suspension_2"}}) {
        const SpecimenDescription d = describeSpecimen(plant);
        ASSERT_EQ(ReferenceModel(plant).numCoordinates(), plant.isCar() ? 6 : 3);
        for (unsigned seed : {1u, 2u, 3u}) {
            EXPECT_LT(compareAtRandomState(plant, d, seed), 1e-12) << element << " seed " << seed;
            // The comparison sees an element 1 % too stiff.
            EXPECT_GT(compareAtRandomState(plant, withStiffness(d, element, 1.01), seed), 1e-4)
                << element << " seed " << seed;
        }
    }
}

}  // namespace vrths
