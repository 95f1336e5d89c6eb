#include "ReferenceModel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "Rk4.h"

namespace vrths {

namespace {

/// Each wheel set's slot in the state: its table's platen displacement.
std::vector<int> platenSlots(const SpecimenDescription& d, int stride) {
    std::vector<int> at;
    for (const SpecimenWheelset& w : d.wheelsets) at.push_back(2 * d.numCoordinates() + stride * w.table);
    return at;
}

}  // namespace

ReferenceModel::ReferenceModel(const PlantParams& params)
    : m_p(params),
      m_d(describeSpecimen(params)),
      m_stride(params.benchmarkActuator() ? 5 : 3),
      m_specimen(m_d, platenSlots(m_d, m_stride)),
      m_n(m_d.numCoordinates()),
      m_tables(params.numTables()) {
    for (int j = 0; j < m_tables; ++j) {
        const TableParams& t = m_p.tableParams(j);
        const double c = 4 * t.bulkModulus / t.volume;
        Table tj{t.pistonArea, t.supplyPressure,      t.oilDensity, t.leakage, m_p.carrierMass(j),
                 -c,           c * t.valveGain * t.kp};
        for (int i : m_d.wheelsetsOnTable(j)) tj.movingMass += m_d.wheelsets[size_t(i)].mass;
        if (!(tj.movingMass > 0))
            throw std::invalid_argument("ReferenceModel: table " + std::to_string(j + 1) +
                                        " moves no mass (benchmark.rod_mass)");
        m_table.push_back(tj);
    }
    for (const SpecimenAnchor& a : m_d.anchors)
        m_anchors.push_back({tableIndex(a.table), a.stiffness, a.damping});
    for (auto* k : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) k->assign(size_t(size()), 0.0);
}

double ReferenceModel::benchmarkForce(double f) const {
    // Every table's limit: a draw perturbs beta1, beta2 and a3 only.
    const double limit = m_p.benchmark.forceLimit;
    return limit > 0 ? std::clamp(f, -limit, limit) : f;
}

double ReferenceModel::actuatorForce(const double* x, int j) const {
    const double f = x[tableIndex(j) + 2];
    return m_p.benchmarkActuator() ? benchmarkForce(f) : m_table[size_t(j)].area * f;
}

double ReferenceModel::loadPressure(const double* x, int j) const {
    return m_p.benchmarkActuator() ? 0.0 : x[tableIndex(j) + 2];
}

bool ReferenceModel::valveClamped(const double* x, int j, double u) const {
    if (m_p.benchmarkActuator()) {
        const double limit = m_p.benchmark.forceLimit;
        return limit > 0 && std::abs(x[tableIndex(j) + 2]) > limit;
    }
    const Table& t = m_table[size_t(j)];
    const double e = u - x[tableIndex(j)];
    const double sgn = (e > 0) - (e < 0);
    return (t.supply - sgn * x[tableIndex(j) + 2]) / t.density <= 0;
}

template <int kN, int kT, bool kBenchmark>
int ReferenceModel::derivativeOf(const double* __restrict x, const double* u, double* __restrict dx) const {
    const int n = kN >= 0 ? kN : m_n, T = kT >= 0 ? kT : m_tables, S = kBenchmark ? 5 : 3;
    const Table* table = m_table.data();
    for (int i = 0; i < n; ++i) dx[i] = x[n + i];
    // Each platen: its actuator's force, less the forces of the elements above its wheel sets.
    for (int j = 0; j < T; ++j) {
        const double f = x[2 * n + S * j + 2];
        dx[2 * n + S * j + 1] = kBenchmark ? benchmarkForce(f) : table[j].area * f;
    }
    m_specimen.accelerations<kN>(x, dx);
    for (const Anchor& a : m_anchors) dx[a.at + 1] -= a.k * x[a.at] + a.c * x[a.at + 1];
    int clamped = 0;
    for (int j = 0; j < T; ++j) {
        const Table& t = table[j];
        const int p = 2 * n + S * j;
        const double x1 = x[p], x2 = x[p + 1];
        dx[p] = x2;
        dx[p + 1] /= t.movingMass;
        if constexpr (kBenchmark) {
            const BenchmarkActuatorParams& b = m_p.benchmarkParams(j);
            const double f = x[p + 2], y = x[p + 3], yRate = x[p + 4];
            dx[p + 2] = y - b.a2 * x2 - b.a3 * f;
            dx[p + 3] = yRate;
            dx[p + 4] = b.a1beta0 * (b.gain * u[j] - x1) - b.beta1 * yRate - b.beta2 * y;
            if (b.forceLimit > 0 && std::abs(f) > b.forceLimit) ++clamped;
        } else {
            const double pL = x[p + 2];
            const double e = u[j] - x1;
            const double sgn = (e > 0) - (e < 0);
            double arg = (t.supply - sgn * pL) / t.density;
            if (arg <= 0) {
                arg = 0;
                ++clamped;
            }
            dx[p + 2] = t.minusC * (t.area * x2 + t.leakage * pL) + t.flowGain * e * std::sqrt(arg);
        }
    }
    return clamped;
}

template <int kN, int kT, bool kBenchmark>
long ReferenceModel::advanceOf(double* x, const double* u, double h, long substeps) {
    const auto f = [this, u](double, const double* s, double* ds) {
        return derivativeOf<kN, kT, kBenchmark>(s, u, ds);
    };
    double *k1 = m_k1.data(), *k2 = m_k2.data(), *k3 = m_k3.data(), *k4 = m_k4.data(), *tmp = m_tmp.data();
    const int n = kN >= 0 && kT >= 0 ? 2 * kN + (kBenchmark ? 5 : 3) * kT : size();
    return rk4Advance(f, 0.0, x, h, substeps, n, k1, k2, k3, k4, tmp);
}

// The plants' shapes known to the compiler (the bare table, the quarter
// vehicle of Tab. 1, the car on 1, 2 or 4 tables): their loops unroll.
#define VRTHS_REFERENCE_SHAPES(CALL)                  \
    if (m_n == 0 && m_tables == 1) return CALL(0, 1); \
    if (m_n == 2 && m_tables == 1) return CALL(2, 1); \
    if (m_n == 6 && m_tables == 1) return CALL(6, 1); \
    if (m_n == 6 && m_tables == 2) return CALL(6, 2); \
    if (m_n == 6 && m_tables == 4) return CALL(6, 4); \
    return CALL(-1, -1);

int ReferenceModel::derivative(const double* x, const double* u, double* dx) const {
    if (m_p.benchmarkActuator()) return derivativeOf<-1, -1, true>(x, u, dx);
#define VRTHS_CALL(N, T) derivativeOf<N, T, false>(x, u, dx)
    VRTHS_REFERENCE_SHAPES(VRTHS_CALL)
#undef VRTHS_CALL
}

long ReferenceModel::advance(double* x, const double* u, double h, long substeps) {
    if (m_p.benchmarkActuator()) return advanceOf<-1, -1, true>(x, u, h, substeps);
#define VRTHS_CALL(N, T) advanceOf<N, T, false>(x, u, h, substeps)
    VRTHS_REFERENCE_SHAPES(VRTHS_CALL)
#undef VRTHS_CALL
}

#undef VRTHS_REFERENCE_SHAPES

}  // namespace vrths
