#include "SampledStandard.h"

#include <vector>

#include "FixedStepLoop.h"
#include "models/Rk4.h"
#include "models/Specimen.h"
#include "models/SpecimenDynamics.h"

namespace vrths {

namespace {

/// Any specimen on ideal tables (header comment): each platen moves
/// linearly from its position at t_k to its target over the sample.
/// State s: the specimen's q, q' (n each), then each table's platen
/// displacement and rate (z_j, v_j; v_j' = 0: RK4 moves the platen along
/// its line).
class IdealTablesPlant final : public FixedStepPlant {
public:
    IdealTablesPlant(const PlantParams& plant, double Ts)
        : m_d(describeSpecimen(plant)),
          m_specimen(m_d, platenSlots(m_d)),
          m_n(m_d.numCoordinates()),
          m_tables(plant.numTables()),
          m_Ts(Ts),
          m_y1(size_t(m_tables), 0.0),
          m_y2(m_y1),
          m_onPlaten(m_y1) {
        for (int j = 0; j < m_tables; ++j) {
            m_platenMass.push_back(plant.tableParams(j).platenMass);
            double m = 0;
            for (int i : m_d.wheelsetsOnTable(j)) m += m_d.wheelsets[size_t(i)].mass;
            m_wheelsetMass.push_back(m);
        }
        for (auto* v : {&m_s, &m_ds, &m_k1, &m_k2, &m_k3, &m_k4, &m_tmp})
            v->assign(size_t(2 * m_n + 2 * m_tables), 0.0);
    }

    void sample(long k, double t, const std::vector<double>&, PlantSample& p) override {
        const double T = m_Ts;
        p.t = t;
        derivative(m_s.data(), m_ds.data());
        p.tables.resize(size_t(m_tables));
        for (int j = 0; j < m_tables; ++j) {
            const size_t J = size_t(j);
            const double y0 = m_s[size_t(platen(j))];
            const double a = k >= 2 ? (y0 - 2 * m_y1[J] + m_y2[J]) / (T * T) : 0.0;
            // The load cell: the platen's and its wheel sets' inertia and the
            // forces of the elements above them.
            p.table(J) = {y0, m_s[size_t(platen(j) + 1)], a, 0.0,
                          m_platenMass[J] * a + (m_wheelsetMass[J] * a + m_onPlaten[J])};
        }
        p.x_masses.assign(m_s.begin(), m_s.begin() + m_n);
        p.a_masses.assign(m_ds.begin() + m_n, m_ds.begin() + 2 * m_n);
    }
    long advance(double, double h, long substeps, const std::vector<double>& target) override {
        for (int j = 0; j < m_tables; ++j) {
            m_y2[size_t(j)] = m_y1[size_t(j)];
            m_y1[size_t(j)] = m_s[size_t(platen(j))];
            m_s[size_t(platen(j) + 1)] = (target[size_t(j)] - m_y1[size_t(j)]) / h;
        }
        const auto f = [this](double, const double* s, double* ds) { derivative(s, ds); };
        double *s = m_s.data(), *k1 = m_k1.data(), *k2 = m_k2.data(), *k3 = m_k3.data(), *k4 = m_k4.data(),
               *tmp = m_tmp.data();
        rk4Advance(f, 0.0, s, h, substeps, int(m_s.size()), k1, k2, k3, k4, tmp);
        for (int j = 0; j < m_tables; ++j) m_s[size_t(platen(j))] = target[size_t(j)];
        return 0;
    }
    bool finite() const override { return allFinite(m_s.data(), m_s.size()); }

private:
    /// Each wheel set's slot in the state: its table's platen.
    static std::vector<int> platenSlots(const SpecimenDescription& d) {
        std::vector<int> at;
        for (const SpecimenWheelset& w : d.wheelsets) at.push_back(2 * d.numCoordinates() + 2 * w.table);
        return at;
    }
    int platen(int j) const { return 2 * m_n + 2 * j; }

    /// ds/dt of the state; the sum of the forces of the elements above each
    /// table's wheel sets into m_onPlaten (upward on the bodies) [N].
    void derivative(const double* s, double* ds) {
        for (int i = 0; i < m_n; ++i) ds[i] = s[m_n + i];
        for (int j = 0; j < m_tables; ++j) ds[platen(j)] = s[platen(j) + 1], ds[platen(j) + 1] = 0;
        m_specimen.accelerations(s, ds);
        for (int j = 0; j < m_tables; ++j) {
            m_onPlaten[size_t(j)] = -ds[platen(j) + 1];
            ds[platen(j) + 1] = 0;  // the platen keeps its rate over the sample
        }
    }

    SpecimenDescription m_d;
    SpecimenDynamics m_specimen;
    int m_n, m_tables;
    double m_Ts;                                                   // [s]
    std::vector<double> m_platenMass, m_wheelsetMass;              // m_t, the sum of its wheel sets' m_w [kg]
    std::vector<double> m_y1, m_y2;                                // the platens at t_k-1, t_k-2 [m]
    std::vector<double> m_onPlaten;                                // [N]
    std::vector<double> m_s, m_ds, m_k1, m_k2, m_k3, m_k4, m_tmp;  // the state and its RK4 stages
};

}  // namespace

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample) {
    const auto start = EngineClock::now();
    IdealTablesPlant model(plant, engine.samplePeriod());
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

}  // namespace vrths
