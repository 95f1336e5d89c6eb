#pragma once
// The car's and the quarter vehicle's linear matrices written out by hand
// (docs/MODEL.md section 14.1): the oracles the tests hold
// specimenMatrices (models/Specimen.h, assembled element by element from a
// description) and the Simbody car against.
//
// The car. Coordinates, upward and nose-up positive, from static
// equilibrium: q = [z_c, theta_c, z_t1, theta_t1, z_t2, theta_t2] (body,
// front bogie at xi = +l_c, rear bogie at xi = -l_c); a point of a body at
// xi moves by z + xi theta. Suspension deflections (r = +1, -1, +1, -1;
// j(i) = 1, 1, 2, 2; s = +1, -1):
//   D1_i = z_wi - z_t,j(i) - r_i l_t theta_t,j(i),  D2_j = z_tj - z_c - s_j l_c theta_c
// so that M q'' + C q' + K q = K_w z_w + C_w z_w' with M = diag(m_c, J_c,
// m_t, J_t, m_t, J_t), E the 4x6 map of q to the axle-box points, K_w =
// k1 E^T, C_w = c1 E^T.
//
// The quarter vehicle: q = the chain's masses, wheel set upward (Tab. 1:
// bogie, car body), z_w its one wheel set.

#include <Eigen/Dense>

#include "models/Specimen.h"

namespace vrths::test {

/// E (4x6): the axle-box points' displacements E q of the car's bogies.
inline Eigen::Matrix<double, 4, 6> carAxleBoxMap(const CarParams& car) {
    const double lt = car.halfWheelbase;
    Eigen::Matrix<double, 4, 6> E = Eigen::Matrix<double, 4, 6>::Zero();
    E(0, 2) = 1, E(0, 3) = lt;   // w1: front bogie, ahead of its centre
    E(1, 2) = 1, E(1, 3) = -lt;  // w2: front bogie, behind
    E(2, 4) = 1, E(2, 5) = lt;   // w3: rear bogie, ahead
    E(3, 4) = 1, E(3, 5) = -lt;  // w4: rear bogie, behind
    return E;
}

/// The car with its four wheel sets as inputs.
inline SpecimenMatrices carMatrices(const CarParams& car) {
    const double lc = car.halfBogieSpacing;
    const Eigen::Matrix<double, 4, 6> E = carAxleBoxMap(car);
    Eigen::Matrix<double, 2, 6> S = Eigen::Matrix<double, 2, 6>::Zero();  // D2 = S q
    S(0, 0) = -1, S(0, 1) = -lc, S(0, 2) = 1;                             // D2_1 = z_t1 - z_c - l_c theta_c
    S(1, 0) = -1, S(1, 1) = lc, S(1, 4) = 1;                              // D2_2 = z_t2 - z_c + l_c theta_c
    SpecimenMatrices m;
    m.M = Eigen::VectorXd((Eigen::VectorXd(6) << car.bodyMass, car.bodyPitchInertia, car.bogieMass,
                           car.bogiePitchInertia, car.bogieMass, car.bogiePitchInertia)
                              .finished())
              .asDiagonal();
    // From the suspensions' energy 1/2 k1 |z_w - E q|^2 + 1/2 k2 |S q|^2 (and the same for the dampers).
    m.K = car.primaryStiffness * E.transpose() * E + car.secondaryStiffness * S.transpose() * S;
    m.C = car.primaryDamping * E.transpose() * E + car.secondaryDamping * S.transpose() * S;
    m.Kw = car.primaryStiffness * E.transpose();
    m.Cw = car.primaryDamping * E.transpose();
    m.coordinates = {"z_carbody",     "theta_carbody", "z_bogie_1",
                     "theta_bogie_1", "z_bogie_2",     "theta_bogie_2"};
    m.lever = {1.0, car.halfBogieSpacing, 1.0, car.halfWheelbase, 1.0, car.halfWheelbase};
    return m;
}

/// The chain of the quarter vehicle with its wheel set as the input.
inline SpecimenMatrices quarterMatrices(const VehicleParams& v) {
    const int n = int(v.masses.size());
    SpecimenMatrices m;
    m.M = Eigen::MatrixXd::Zero(n, n);
    m.K = Eigen::MatrixXd::Zero(n, n);
    m.C = Eigen::MatrixXd::Zero(n, n);
    m.Kw = Eigen::MatrixXd::Zero(n, 1);
    m.Cw = Eigen::MatrixXd::Zero(n, 1);
    for (int i = 0; i < n; ++i) {
        m.M(i, i) = v.masses[size_t(i)];
        // suspension i between mass i-1 (the wheel set for i = 0) and mass i
        const double k = v.stiffnesses[size_t(i)], c = v.dampings[size_t(i)];
        m.K(i, i) += k, m.C(i, i) += c;
        if (i == 0) {
            m.Kw(0, 0) = k, m.Cw(0, 0) = c;
        } else {
            m.K(i - 1, i - 1) += k, m.C(i - 1, i - 1) += c;
            m.K(i, i - 1) = m.K(i - 1, i) = -k;
            m.C(i, i - 1) = m.C(i - 1, i) = -c;
        }
    }
    const std::vector<std::string> names = v.massNames();
    for (int i = 0; i < n; ++i) m.coordinates.push_back("x_" + names[size_t(i)]);
    m.lever.assign(size_t(n), 1.0);
    return m;
}

}  // namespace vrths::test
