#include "ReferenceModel.h"

#include <algorithm>
#include <cmath>

#include "Rk4.h"

namespace vrths {

ReferenceModel::ReferenceModel(const PlantParams& params) : m_p(params), m_n(params.numMasses()) {
    const TableParams& t = m_p.table;
    m_area = t.pistonArea;
    m_supply = t.supplyPressure;
    m_density = t.oilDensity;
    m_leakage = t.leakage;
    m_movingMass = m_p.movingMass();
    const double c = 4 * t.bulkModulus / t.volume;
    m_minusC = -c;
    m_flowGain = c * t.valveGain * t.kp;
    const VehicleParams& v = m_p.vehicle;
    m_stiffness.assign(v.stiffnesses.begin(), v.stiffnesses.begin() + m_n);
    m_damping.assign(v.dampings.begin(), v.dampings.begin() + m_n);
    m_mass.assign(v.masses.begin(), v.masses.begin() + m_n);
    const size_t n = size_t(size());
    for (auto* k : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) k->assign(n, 0.0);
}

template <int kN>
bool ReferenceModel::derivativeOf(const double* x, double u, double* dx) const {
    const int N = kN >= 0 ? kN : m_n;
    const double x1 = x[0], x2 = x[1], pL = x[2];

    // Suspension force F_i below each sprung mass i (positive pushes mass i
    // in +x), lower body i-1 being the platen for i = 0.
    double forceOnPlaten = m_area * pL;
    double xl = x1, vl = x2;
    const double *k = m_stiffness.data(), *c = m_damping.data(), *m = m_mass.data();
    for (int i = 0; i < N; ++i) {
        const double xi = x[3 + 2 * i], vi = x[4 + 2 * i];
        const double F = k[i] * (xl - xi) + c[i] * (vl - vi);
        if (i == 0)
            forceOnPlaten -= F;
        else
            dx[4 + 2 * (i - 1)] -= F / m[i - 1];
        dx[3 + 2 * i] = vi;
        dx[4 + 2 * i] = F / m[i];
        xl = xi;
        vl = vi;
    }
    dx[0] = x2;
    dx[1] = forceOnPlaten / m_movingMass;

    const double e = u - x1;
    const double sgn = (e > 0) - (e < 0);
    double arg = (m_supply - sgn * pL) / m_density;
    const bool clamped = arg <= 0;
    if (clamped) arg = 0;
    dx[2] = m_minusC * (m_area * x2 + m_leakage * pL) + m_flowGain * e * std::sqrt(arg);
    return clamped;
}

template <int kN>
long ReferenceModel::advanceOf(double* x, double u, double h, long substeps) {
    const auto f = [this, u](double, const double* s, double* ds) { return derivativeOf<kN>(s, u, ds); };
    double *k1 = m_k1.data(), *k2 = m_k2.data(), *k3 = m_k3.data(), *k4 = m_k4.data(), *tmp = m_tmp.data();
    return rk4Advance(f, 0.0, x, h, substeps, kN >= 0 ? 3 + 2 * kN : size(), k1, k2, k3, k4, tmp);
}

bool ReferenceModel::derivative(const double* x, double u, double* dx) const {
    switch (m_n) {
        case 0:
            return derivativeOf<0>(x, u, dx);
        case 1:
            return derivativeOf<1>(x, u, dx);
        case 2:
            return derivativeOf<2>(x, u, dx);
        default:
            return derivativeOf<-1>(x, u, dx);
    }
}

long ReferenceModel::advance(double* x, double u, double h, long substeps) {
    switch (m_n) {
        case 0:
            return advanceOf<0>(x, u, h, substeps);
        case 1:
            return advanceOf<1>(x, u, h, substeps);
        case 2:
            return advanceOf<2>(x, u, h, substeps);
        default:
            return advanceOf<-1>(x, u, h, substeps);
    }
}

}  // namespace vrths
