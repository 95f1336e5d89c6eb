#include "SampledStandard.h"

#include <Eigen/Dense>
#include <vector>

#include "CarEngines.h"
#include "FixedStepLoop.h"
#include "bridge/QuarterVehicleChain.h"

namespace vrths {

namespace {

/// The quarter vehicle's chain on an ideal table (header comment).
class QuarterSampledPlant final : public FixedStepPlant {
public:
    QuarterSampledPlant(const PlantParams& plant, double Ts)
        : m_vehicle(plant.vehicle), m_masses(plant.numMasses()), m_Ts(Ts) {
        // The chain on the table (none on a bare table).
        m_vehicle.masses.resize(size_t(m_masses));
        m_vehicle.stiffnesses.resize(size_t(m_masses));
        m_vehicle.dampings.resize(size_t(m_masses));
        for (auto* v : {&m_s, &m_ds, &m_k1, &m_k2, &m_k3, &m_k4, &m_tmp})
            *v = Eigen::VectorXd::Zero(2 * m_masses);
    }

    void sample(long k, double t, const std::vector<double>&, PlantSample& p) override {
        p.t = t;
        p.x_table = m_y0;
        p.v_table = m_vb;
        p.a_table = k >= 2 ? (m_y0 - 2 * m_y1 + m_y2) / (m_Ts * m_Ts) : 0.0;
        sprungChainDerivative(m_vehicle, m_y0, m_vb, m_s, m_ds);
        p.x_masses.resize(size_t(m_masses));
        p.a_masses.resize(size_t(m_masses));
        for (int i = 0; i < m_masses; ++i) {
            p.x_masses[size_t(i)] = m_s[2 * i];
            p.a_masses[size_t(i)] = m_ds[2 * i + 1];
        }
    }
    long advance(double, double h, long substeps, const std::vector<double>& u) override {
        // The chain with the wheel moving linearly to the target u[0].
        const double target = u[0], vNext = (target - m_y0) / h, dt = h / double(substeps);
        for (long j = 0; j < substeps; ++j)
            advanceSprungChain(m_vehicle, m_y0 + vNext * double(j) * dt, vNext, dt, m_s, m_k1, m_k2, m_k3,
                               m_k4, m_tmp);
        m_y2 = m_y1;
        m_y1 = m_y0;
        m_y0 = target;
        m_vb = vNext;
        return 0;
    }
    bool finite() const override { return m_s.allFinite(); }

private:
    VehicleParams m_vehicle;
    int m_masses;
    double m_Ts;                          // [s]
    double m_y0 = 0, m_y1 = 0, m_y2 = 0;  // wheel at t_k, t_k-1, t_k-2 [m]
    double m_vb = 0;                      // wheel velocity of the interval ending at t_k [m/s]
    Eigen::VectorXd m_s, m_ds, m_k1, m_k2, m_k3, m_k4, m_tmp;  // the chain and its RK4 stages
};

}  // namespace

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample) {
    if (plant.isCar()) return runCarSampledStandardEngine(engine, plant, loop, lastSample);
    const auto start = EngineClock::now();
    QuarterSampledPlant model(plant, engine.samplePeriod());
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

}  // namespace vrths
