#include "CarReferenceModel.h"

#include <cmath>
#include <stdexcept>

#include "Rk4.h"
#include "Specimen.h"

namespace vrths {

CarReferenceModel::CarReferenceModel(const PlantParams& params) : m_p(params), m_tables(params.tables) {
    if (!params.isCar())
        throw std::invalid_argument("CarReferenceModel: the plant's specimen is not the car");
    m_tableOf.assign(4, 0);
    m_platen.assign(size_t(m_tables), 0.0);
    for (int j = 0; j < m_tables; ++j) {
        m_platen[size_t(j)] = params.tableParams(j).platenMass;
        for (int i : wheelsetsOnTable(m_tables, j)) {
            m_tableOf[size_t(i)] = j;
            m_platen[size_t(j)] += params.car.wheelsetMass;
        }
    }
    for (auto* k : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) k->assign(size_t(size()), 0.0);
}

bool CarReferenceModel::valveClamped(const double* x, int j, double u) const {
    const TableParams& t = m_p.tableParams(j);
    const double e = u - x[12 + 3 * j];
    const double sgn = (e > 0) - (e < 0);
    return (t.supplyPressure - sgn * x[14 + 3 * j]) / t.oilDensity <= 0;
}

int CarReferenceModel::derivative(const double* x, const double* u, double* dx) const {
    const CarParams& c = m_p.car;
    const double lc = c.halfBogieSpacing, lt = c.halfWheelbase;
    const double *q = x, *qd = x + 6;
    // Secondary, bogie j at xi = +-l_c.
    double F2[2];
    for (int j = 0; j < 2; ++j) {
        const double s = j == 0 ? 1.0 : -1.0;
        const double d = q[2 + 2 * j] - q[0] - s * lc * q[1], dd = qd[2 + 2 * j] - qd[0] - s * lc * qd[1];
        F2[j] = c.secondaryStiffness * d + c.secondaryDamping * dd;
    }
    // Primary, wheel set i at xi = r_i l_t on bogie i/2, on its table's platen.
    double F1[4], onPlaten[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; ++i) {
        const int b = i / 2, p = m_tableOf[size_t(i)];
        const double r = i % 2 == 0 ? 1.0 : -1.0;
        const double d = x[12 + 3 * p] - q[2 + 2 * b] - r * lt * q[3 + 2 * b];
        const double dd = x[13 + 3 * p] - qd[2 + 2 * b] - r * lt * qd[3 + 2 * b];
        F1[i] = c.primaryStiffness * d + c.primaryDamping * dd;
        onPlaten[p] += F1[i];
    }
    for (int i = 0; i < 6; ++i) dx[i] = qd[i];
    dx[6] = (F2[0] + F2[1]) / c.bodyMass;
    dx[7] = lc * (F2[0] - F2[1]) / c.bodyPitchInertia;
    for (int b = 0; b < 2; ++b) {
        dx[8 + 2 * b] = (F1[2 * b] + F1[2 * b + 1] - F2[b]) / c.bogieMass;
        dx[9 + 2 * b] = lt * (F1[2 * b] - F1[2 * b + 1]) / c.bogiePitchInertia;
    }
    // Each table: Eq. 13 (as models/ReferenceModel.h) with its platen's load.
    int clamped = 0;
    for (int j = 0; j < m_tables; ++j) {
        const TableParams& t = m_p.tableParams(j);
        const double cOil = 4 * t.bulkModulus / t.volume;
        const double x1 = x[12 + 3 * j], x2 = x[13 + 3 * j], pL = x[14 + 3 * j];
        dx[12 + 3 * j] = x2;
        dx[13 + 3 * j] = (t.pistonArea * pL - onPlaten[j]) / m_platen[size_t(j)];
        const double e = u[j] - x1;
        const double sgn = (e > 0) - (e < 0);
        double arg = (t.supplyPressure - sgn * pL) / t.oilDensity;
        if (arg <= 0) {
            arg = 0;
            ++clamped;
        }
        dx[14 + 3 * j] =
            -cOil * (t.pistonArea * x2 + t.leakage * pL) + cOil * t.valveGain * t.kp * e * std::sqrt(arg);
    }
    return clamped;
}

long CarReferenceModel::advance(double* x, const double* u, double h, long substeps) {
    const auto f = [this, u](double, const double* s, double* ds) { return derivative(s, u, ds); };
    double *k1 = m_k1.data(), *k2 = m_k2.data(), *k3 = m_k3.data(), *k4 = m_k4.data(), *tmp = m_tmp.data();
    return rk4Advance(f, 0.0, x, h, substeps, size(), k1, k2, k3, k4, tmp);
}

}  // namespace vrths
