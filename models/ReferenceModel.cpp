#include "ReferenceModel.h"

#include <algorithm>
#include <cmath>

namespace vrths {

ReferenceModel::ReferenceModel(const PlantParams& params) : m_p(params), m_n(params.numMasses()) {
    const int n = size();
    m_k1.resize(n); m_k2.resize(n); m_k3.resize(n); m_k4.resize(n); m_tmp.resize(n);
}

bool ReferenceModel::derivative(const Eigen::VectorXd& x, double u, Eigen::VectorXd& dx) const {
    const TableParams& t = m_p.table;
    const VehicleParams& v = m_p.vehicle;
    const double x1 = x[0], x2 = x[1], pL = x[2];

    // Suspension force F_i below each sprung mass i (positive pushes mass i
    // in +x), lower body i-1 being the platen for i = 0.
    double forceOnPlaten = t.pistonArea * pL;
    for (int i = 0; i < m_n; ++i) {
        const double xl = i == 0 ? x1 : x[3 + 2 * (i - 1)];
        const double vl = i == 0 ? x2 : x[4 + 2 * (i - 1)];
        const double F = v.stiffnesses[size_t(i)] * (xl - x[3 + 2 * i]) +
                         v.dampings[size_t(i)] * (vl - x[4 + 2 * i]);
        if (i == 0) forceOnPlaten -= F;
        else dx[4 + 2 * (i - 1)] -= F / v.masses[size_t(i - 1)];
        dx[3 + 2 * i] = x[4 + 2 * i];
        dx[4 + 2 * i] = F / v.masses[size_t(i)];
    }
    dx[0] = x2;
    dx[1] = forceOnPlaten / m_p.movingMass();

    const double e = u - x1;
    const double sgn = (e > 0) - (e < 0);
    double arg = (t.supplyPressure - sgn * pL) / t.oilDensity;
    const bool clamped = arg <= 0;
    if (clamped) arg = 0;
    const double c = 4 * t.bulkModulus / t.volume;
    dx[2] = -c * (t.pistonArea * x2 + t.leakage * pL) + c * t.valveGain * t.kp * e * std::sqrt(arg);
    return clamped;
}

long ReferenceModel::advance(Eigen::VectorXd& x, double u, double h, long substeps) {
    const double dt = h / double(substeps);
    long clamps = 0;
    for (long s = 0; s < substeps; ++s) {
        clamps += derivative(x, u, m_k1);
        m_tmp = x + 0.5 * dt * m_k1;
        clamps += derivative(m_tmp, u, m_k2);
        m_tmp = x + 0.5 * dt * m_k2;
        clamps += derivative(m_tmp, u, m_k3);
        m_tmp = x + dt * m_k3;
        clamps += derivative(m_tmp, u, m_k4);
        x += (dt / 6.0) * (m_k1 + 2 * m_k2 + 2 * m_k3 + m_k4);
    }
    return clamps;
}

}  // namespace vrths
