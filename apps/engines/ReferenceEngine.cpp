// The reference engine: the Eigen reference models under the fixed-step loop.
#include <vector>

#include "CarEngines.h"
#include "Engines.h"
#include "FixedStepLoop.h"
#include "models/CarReferenceModel.h"
#include "models/ReferenceModel.h"

namespace vrths {

namespace {

/// The quarter vehicle (or the bare table) on its table: ReferenceModel.
class QuarterReferencePlant final : public FixedStepPlant {
public:
    explicit QuarterReferencePlant(const PlantParams& plant)
        : m_model(plant), m_area(plant.table.pistonArea), m_x(size_t(m_model.size()), 0.0), m_dx(m_x) {}

    void sample(long, double t, const std::vector<double>& held, PlantSample& s) override {
        const int N = m_model.numMasses();
        s.t = t;
        s.valveSaturated = m_model.derivative(m_x.data(), held[0], m_dx.data());
        s.x_table = m_x[0];
        s.v_table = m_x[1];
        s.a_table = m_dx[1];
        s.p_load = m_x[2];
        s.F_actuator = m_area * m_x[2];
        s.x_masses.resize(size_t(N));
        s.a_masses.resize(size_t(N));
        for (int i = 0; i < N; ++i) {
            s.x_masses[size_t(i)] = m_x[size_t(3 + 2 * i)];
            s.a_masses[size_t(i)] = m_dx[size_t(4 + 2 * i)];
        }
    }
    long advance(double, double h, long substeps, const std::vector<double>& u) override {
        return m_model.advance(m_x.data(), u[0], h, substeps);
    }
    bool finite() const override { return allFinite(m_x.data(), m_x.size()); }

private:
    ReferenceModel m_model;
    double m_area;  // A_p [m^2]
    std::vector<double> m_x, m_dx;
};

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

}  // namespace

EngineStats runReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                               long lastSample) {
    if (plant.isCar()) return runCarReferenceEngine(engine, plant, loop, lastSample);
    const auto start = EngineClock::now();
    QuarterReferencePlant model(plant);
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

EngineStats runCarReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                  long lastSample) {
    const auto start = EngineClock::now();
    CarReferencePlant model(plant);
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

}  // namespace vrths
