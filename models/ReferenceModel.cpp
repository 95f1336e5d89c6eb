#include "ReferenceModel.h"

#include <cmath>

#include "Rk4.h"

namespace vrths {

ReferenceModel::ReferenceModel(const PlantParams& params)
    : m_p(params),
      m_d(describeSpecimen(params)),
      m_specimen(m_d),
      m_n(m_d.numCoordinates()),
      m_tables(params.numTables()),
      m_tableOf(size_t(m_d.numWheelsets()), 0) {
    for (int j = 0; j < m_tables; ++j) {
        const TableParams& t = m_p.tableParams(j);
        const double c = 4 * t.bulkModulus / t.volume;
        Table tj{t.pistonArea, t.supplyPressure,       t.oilDensity,           t.leakage, t.platenMass,
                 -c,           c * t.valveGain * t.kp, m_d.wheelsetsOnTable(j)};
        for (int i : tj.wheelsets) {
            tj.movingMass += m_d.wheelsets[size_t(i)].mass;
            m_tableOf[size_t(i)] = j;
        }
        m_table.push_back(tj);
    }
    for (auto* w : {&m_zw, &m_vw, &m_Fw}) w->assign(size_t(m_d.numWheelsets()), 0.0);
    for (auto* k : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) k->assign(size_t(size()), 0.0);
}

bool ReferenceModel::valveClamped(const double* x, int j, double u) const {
    const Table& t = m_table[size_t(j)];
    const double e = u - x[tableIndex(j)];
    const double sgn = (e > 0) - (e < 0);
    return (t.supply - sgn * x[tableIndex(j) + 2]) / t.density <= 0;
}

int ReferenceModel::derivative(const double* x, const double* u, double* dx) const {
    const int n = m_n;
    for (size_t i = 0; i < m_tableOf.size(); ++i) {
        const int p = tableIndex(m_tableOf[i]);
        m_zw[i] = x[p];
        m_vw[i] = x[p + 1];
    }
    for (int i = 0; i < n; ++i) dx[i] = x[n + i];
    m_specimen.accelerations(x, x + n, m_zw.data(), m_vw.data(), dx + n, m_Fw.data());

    int clamped = 0;
    for (int j = 0; j < m_tables; ++j) {
        const Table& t = m_table[size_t(j)];
        const int p = tableIndex(j);
        const double x1 = x[p], x2 = x[p + 1], pL = x[p + 2];
        double force = t.area * pL;
        for (int i : t.wheelsets) force -= m_Fw[size_t(i)];
        dx[p] = x2;
        dx[p + 1] = force / t.movingMass;
        const double e = u[j] - x1;
        const double sgn = (e > 0) - (e < 0);
        double arg = (t.supply - sgn * pL) / t.density;
        if (arg <= 0) {
            arg = 0;
            ++clamped;
        }
        dx[p + 2] = t.minusC * (t.area * x2 + t.leakage * pL) + t.flowGain * e * std::sqrt(arg);
    }
    return clamped;
}

long ReferenceModel::advance(double* x, const double* u, double h, long substeps) {
    const auto f = [this, u](double, const double* s, double* ds) { return derivative(s, u, ds); };
    double *k1 = m_k1.data(), *k2 = m_k2.data(), *k3 = m_k3.data(), *k4 = m_k4.data(), *tmp = m_tmp.data();
    return rk4Advance(f, 0.0, x, h, substeps, size(), k1, k2, k3, k4, tmp);
}

}  // namespace vrths
