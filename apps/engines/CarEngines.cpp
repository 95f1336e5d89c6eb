#include "CarEngines.h"

#include <Eigen/Dense>
#include <vector>

#include "FixedStepLoop.h"
#include "SimbodyCarPlant.h"
#include "SimbodyCarStandardPlant.h"
#include "StandardEngine.h"
#include "bridge/CarStandardModel.h"
#include "bridge/VbiSubstructure.h"
#include "models/CarReferenceModel.h"
#include "models/Rk4.h"
#include "models/Specimen.h"

namespace vrths {

namespace {

/// The car on its tables: CarReferenceModel.
class CarReferencePlant final : public FixedStepPlant {
public:
    explicit CarReferencePlant(const PlantParams& plant)
        : m_plant(plant), m_model(plant), m_x(size_t(m_model.size()), 0.0), m_dx(m_x) {}

    void sample(long, double t, const std::vector<double>& held, PlantSample& s) override {
        s.t = t;
        m_model.derivative(m_x.data(), held.data(), m_dx.data());
        for (int j = 0; j < m_model.numTables(); ++j) {
            TableSample tj;
            tj.x_table = m_x[size_t(12 + 3 * j)];
            tj.v_table = m_x[size_t(13 + 3 * j)];
            tj.a_table = m_dx[size_t(13 + 3 * j)];
            tj.p_load = m_x[size_t(14 + 3 * j)];
            tj.F_actuator = m_plant.tableParams(j).pistonArea * tj.p_load;
            tj.valveSaturated = m_model.valveClamped(m_x.data(), j, held[size_t(j)]);
            s.setTable(size_t(j), tj);
        }
        s.x_masses.assign(m_x.begin(), m_x.begin() + 6);
        s.a_masses.assign(m_dx.begin() + 6, m_dx.begin() + 12);
    }
    long advance(double, double h, long substeps, const std::vector<double>& u) override {
        return m_model.advance(m_x.data(), u.data(), h, substeps);
    }
    bool finite() const override { return allFinite(m_x.data(), m_x.size()); }

private:
    PlantParams m_plant;
    CarReferenceModel m_model;
    std::vector<double> m_x, m_dx;
};

/// The car and the bridge, every platen on the track: CarStandardModel.
class CarStandardPlant final : public BridgeModelPlant<CarStandardModel> {
public:
    CarStandardPlant(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                     const PlantParams& plant)
        : BridgeModelPlant(bridge, vbi, irregularity, plant), m_spans(bridge.numSpans()) {}

    void sample(long, double t, const std::vector<double>&, PlantSample& s) override {
        CarStandardModel::Outputs out;
        m_model.derivative(t, m_x, m_dx, &out);
        s.t = t;
        for (int j = 0; j < m_model.numTables(); ++j) {
            TableSample tj;
            tj.x_table = out.tableX[size_t(j)];
            tj.v_table = out.tableV[size_t(j)];
            tj.a_table = out.tableA[size_t(j)];
            s.setTable(size_t(j), tj);
        }
        const int n = m_model.numModes();
        s.x_masses.assign(m_x.data() + 2 * n, m_x.data() + 2 * n + 6);
        s.a_masses = out.carAcceleration;
        std::vector<double> mid;
        for (int j = 0; j < m_spans; ++j) mid.push_back(m_model.midspan(m_x, j));
        s.extras = carStandardExtras(m_vbi.frontAt(t), out.axleLoad, out.axleTrack, out.irregularity, mid);
    }

private:
    int m_spans;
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

EngineStats runSimbodyCarEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                long lastSample) {
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "simbody";
    SimbodyCarPlant model(plant);
    runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [&model](SimTK::State& s, const std::vector<double>& u) { model.setCommands(s, u); }, stats);
    stats.clampedEvaluations = model.clampedEvaluations();
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runCarReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                  long lastSample) {
    const auto start = EngineClock::now();
    CarReferencePlant model(plant);
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    return runStandardModel<CarStandardPlant, SimbodyCarStandardPlant>(engine, plant, setup, loop,
                                                                       lastSample);
}

EngineStats runCarSampledStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                        SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    CarSampledPlant model(plant, engine.samplePeriod());
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

}  // namespace vrths
