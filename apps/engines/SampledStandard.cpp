#include "SampledStandard.h"

#include <Eigen/Dense>
#include <vector>

#include "CarEngines.h"
#include "FixedStepLoop.h"
#include "bridge/QuarterVehicleChain.h"
#include "models/Rk4.h"
#include "models/Specimen.h"

namespace vrths {

namespace {

/// The quarter vehicle's chain on an ideal table (header comment).
class QuarterSampledPlant final : public FixedStepPlant {
public:
    QuarterSampledPlant(const PlantParams& plant, double Ts)
        : m_vehicle(plant.vehicle), m_masses(plant.numMasses()), m_movingMass(plant.movingMass()), m_Ts(Ts) {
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
        const double F0 = sprungChainDerivative(m_vehicle, m_y0, m_vb, m_s, m_ds);
        // The load cell: the platen and wheel set's inertia and the primary suspension.
        p.F_actuator = m_movingMass * p.a_table + F0;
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
    double m_movingMass;                  // m_t + m_w [kg]
    double m_Ts;                          // [s]
    double m_y0 = 0, m_y1 = 0, m_y2 = 0;  // wheel at t_k, t_k-1, t_k-2 [m]
    double m_vb = 0;                      // wheel velocity of the interval ending at t_k [m/s]
    Eigen::VectorXd m_s, m_ds, m_k1, m_k2, m_k3, m_k4, m_tmp;  // the chain and its RK4 stages
};

/// The car on ideal tables (runCarSampledStandardEngine): each platen moves
/// linearly from its position at t_k to its target over the sample.
class CarSampledPlant final : public FixedStepPlant {
public:
    CarSampledPlant(const PlantParams& plant, double Ts)
        : m_car(plant.car),
          m_platenMass(plant.table.platenMass),
          m_Ts(Ts),
          m_tables(plant.numTables()),
          m_m(carMatrices(plant.car)),
          m_E(carAxleBoxMap(plant.car)),
          m_invM(m_m.M.diagonal().cwiseInverse()),
          m_tableOf(4, 0),
          m_y0(size_t(m_tables), 0.0),
          m_y1(m_y0),
          m_y2(m_y0),
          m_vb(m_y0),
          m_vNext(m_y0),
          m_xs(m_y0) {
        for (int j = 0; j < m_tables; ++j)
            for (int i : wheelsetsOnTable(m_tables, j)) m_tableOf[size_t(i)] = j;
        for (auto* v : {&m_s, &m_ds, &m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) *v = Eigen::VectorXd::Zero(12);
    }

    void sample(long k, double t, const std::vector<double>&, PlantSample& p) override {
        const double T = m_Ts;
        p.t = t;
        Eigen::Vector4d zw, zwd;
        wheelsets(m_y0, m_vb, zw, zwd);
        derivative(m_s, zw, zwd, m_ds);
        const Eigen::Vector4d F1 = m_car.primaryStiffness * (zw - m_E * m_s.head(6)) +
                                   m_car.primaryDamping * (zwd - m_E * m_s.tail(6));
        for (int j = 0; j < m_tables; ++j) {
            const size_t J = size_t(j);
            TableSample tj;
            tj.x_table = m_y0[J];
            tj.v_table = m_vb[J];
            tj.a_table = k >= 2 ? (m_y0[J] - 2 * m_y1[J] + m_y2[J]) / (T * T) : 0.0;
            double FL = 0;
            for (int i : wheelsetsOnTable(m_tables, j)) FL += m_car.wheelsetMass * tj.a_table + F1[i];
            tj.F_actuator = m_platenMass * tj.a_table + FL;
            p.setTable(J, tj);
        }
        p.x_masses.assign(m_s.data(), m_s.data() + 6);
        p.a_masses.assign(m_ds.data() + 6, m_ds.data() + 12);
    }
    long advance(double, double h, long substeps, const std::vector<double>& target) override {
        for (int j = 0; j < m_tables; ++j) m_vNext[size_t(j)] = (target[size_t(j)] - m_y0[size_t(j)]) / h;
        // tau from t_k: each platen at y0 + vNext tau.
        const auto f = [this](double tau, const Eigen::VectorXd& s, Eigen::VectorXd& ds) {
            for (int j = 0; j < m_tables; ++j) m_xs[size_t(j)] = m_y0[size_t(j)] + m_vNext[size_t(j)] * tau;
            Eigen::Vector4d zw, zwd;
            wheelsets(m_xs, m_vNext, zw, zwd);
            derivative(s, zw, zwd, ds);
        };
        rk4Advance(f, 0.0, m_s, h, substeps, 12, m_k1, m_k2, m_k3, m_k4, m_tmp);
        m_y2 = m_y1;
        m_y1 = m_y0;
        for (int j = 0; j < m_tables; ++j) m_y0[size_t(j)] = target[size_t(j)];
        m_vb = m_vNext;
        return 0;
    }
    bool finite() const override { return m_s.allFinite(); }

private:
    /// The wheel sets on the platens at positions x and rates v (per table).
    void wheelsets(const std::vector<double>& x, const std::vector<double>& v, Eigen::Vector4d& zw,
                   Eigen::Vector4d& zwd) const {
        for (int i = 0; i < 4; ++i)
            zw[i] = x[size_t(m_tableOf[size_t(i)])], zwd[i] = v[size_t(m_tableOf[size_t(i)])];
    }
    /// The car's ds/dt on wheel sets at zw, zwd.
    void derivative(const Eigen::VectorXd& s, const Eigen::Vector4d& zw, const Eigen::Vector4d& zwd,
                    Eigen::VectorXd& ds) const {
        ds.head(6) = s.tail(6);
        ds.tail(6) =
            m_invM.asDiagonal() * (-m_m.C * s.tail(6) - m_m.K * s.head(6) + m_m.Kw * zw + m_m.Cw * zwd);
    }

    CarParams m_car;
    double m_platenMass;  // m_t [kg]
    double m_Ts;          // [s]
    int m_tables;
    SpecimenMatrices m_m;
    Eigen::Matrix<double, 4, 6> m_E;
    Eigen::VectorXd m_invM;
    std::vector<int> m_tableOf;  // table of each wheel set
    // Platens at t_k, t_k-1, t_k-2, their rates over the last and the next sample, at a stage.
    std::vector<double> m_y0, m_y1, m_y2, m_vb, m_vNext, m_xs;
    Eigen::VectorXd m_s, m_ds, m_k1, m_k2, m_k3, m_k4, m_tmp;  // the car's [q; q'] and RK4 stages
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

EngineStats runCarSampledStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                        SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    CarSampledPlant model(plant, engine.samplePeriod());
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

}  // namespace vrths
