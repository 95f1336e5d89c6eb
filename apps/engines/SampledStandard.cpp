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
class IdealTablesPlant final : public FixedStepPlant {
public:
    IdealTablesPlant(const PlantParams& plant, double Ts)
        : m_d(describeSpecimen(plant)),
          m_specimen(m_d),
          m_n(m_d.numCoordinates()),
          m_tables(plant.numTables()),
          m_Ts(Ts),
          m_y0(size_t(m_tables), 0.0),
          m_y1(m_y0),
          m_y2(m_y0),
          m_vb(m_y0),
          m_vNext(m_y0),
          m_zw(size_t(m_d.numWheelsets()), 0.0),
          m_vw(m_zw),
          m_Fw(m_zw) {
        for (int j = 0; j < m_tables; ++j) m_platenMass.push_back(plant.tableParams(j).platenMass);
        for (auto* v : {&m_s, &m_ds, &m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) v->assign(size_t(2 * m_n), 0.0);
    }

    void sample(long k, double t, const std::vector<double>&, PlantSample& p) override {
        const double T = m_Ts;
        p.t = t;
        derivative(0.0, m_y0, m_vb, m_s.data(), m_ds.data());
        for (int j = 0; j < m_tables; ++j) {
            const size_t J = size_t(j);
            TableSample tj;
            tj.x_table = m_y0[J];
            tj.v_table = m_vb[J];
            tj.a_table = k >= 2 ? (m_y0[J] - 2 * m_y1[J] + m_y2[J]) / (T * T) : 0.0;
            // The load cell: the platen's inertia and what its wheel sets need.
            double FL = 0;
            for (int i : m_d.wheelsetsOnTable(j))
                FL += m_d.wheelsets[size_t(i)].mass * tj.a_table + m_Fw[size_t(i)];
            tj.F_actuator = m_platenMass[J] * tj.a_table + FL;
            p.setTable(J, tj);
        }
        p.x_masses.assign(m_s.begin(), m_s.begin() + m_n);
        p.a_masses.assign(m_ds.begin() + m_n, m_ds.end());
    }
    long advance(double, double h, long substeps, const std::vector<double>& target) override {
        for (int j = 0; j < m_tables; ++j) m_vNext[size_t(j)] = (target[size_t(j)] - m_y0[size_t(j)]) / h;
        // tau from t_k: each platen at y0 + vNext tau.
        const auto f = [this](double tau, const double* s, double* ds) {
            derivative(tau, m_y0, m_vNext, s, ds);
        };
        double *s = m_s.data(), *k1 = m_k1.data(), *k2 = m_k2.data(), *k3 = m_k3.data(), *k4 = m_k4.data(),
               *tmp = m_tmp.data();
        rk4Advance(f, 0.0, s, h, substeps, 2 * m_n, k1, k2, k3, k4, tmp);
        m_y2 = m_y1;
        m_y1 = m_y0;
        for (int j = 0; j < m_tables; ++j) m_y0[size_t(j)] = target[size_t(j)];
        m_vb = m_vNext;
        return 0;
    }
    bool finite() const override { return allFinite(m_s.data(), m_s.size()); }

private:
    /// ds/dt of the specimen's [q; q'] at tau with the platens at y + v tau
    /// moving at v (per table); the wheel sets' element forces into m_Fw.
    void derivative(double tau, const std::vector<double>& y, const std::vector<double>& v, const double* s,
                    double* ds) {
        for (size_t i = 0; i < m_zw.size(); ++i) {
            const size_t j = size_t(m_d.wheelsets[i].table);
            m_zw[i] = y[j] + v[j] * tau;
            m_vw[i] = v[j];
        }
        for (int i = 0; i < m_n; ++i) ds[i] = s[m_n + i];
        m_specimen.accelerations(s, s + m_n, m_zw.data(), m_vw.data(), ds + m_n, m_Fw.data());
    }

    SpecimenDescription m_d;
    SpecimenDynamics m_specimen;
    int m_n, m_tables;
    double m_Ts;                       // [s]
    std::vector<double> m_platenMass;  // m_t of each table [kg]
    // Platens at t_k, t_k-1, t_k-2 [m], their rates over the last and the next sample [m/s].
    std::vector<double> m_y0, m_y1, m_y2, m_vb, m_vNext;
    std::vector<double> m_zw, m_vw, m_Fw;                          // the wheel sets at a stage [m, m/s, N]
    std::vector<double> m_s, m_ds, m_k1, m_k2, m_k3, m_k4, m_tmp;  // [q; q'] and the RK4 stages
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
