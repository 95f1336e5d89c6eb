// The reference engine: the Eigen reference model of any specimen (or none:
// the bare table) on its tables (models/ReferenceModel) under the fixed-step
// loop.
#include <vector>

#include "Engines.h"
#include "FixedStepLoop.h"
#include "models/ReferenceModel.h"

namespace vrths {

namespace {

class ReferencePlant final : public FixedStepPlant {
public:
    explicit ReferencePlant(const PlantParams& plant)
        : m_model(plant), m_x(size_t(m_model.size()), 0.0), m_dx(m_x) {}

    void sample(long, double t, const std::vector<double>& held, PlantSample& s) override {
        const size_t n = size_t(m_model.numCoordinates());
        s.t = t;
        m_model.derivative(m_x.data(), held.data(), m_dx.data());
        s.tables.resize(size_t(m_model.numTables()));
        for (int j = 0; j < m_model.numTables(); ++j) {
            const size_t p = size_t(m_model.tableIndex(j));
            s.table(size_t(j)) = {m_x[p],
                                  m_x[p + 1],
                                  m_dx[p + 1],
                                  m_model.loadPressure(m_x.data(), j),
                                  m_model.actuatorForce(m_x.data(), j),
                                  m_model.valveClamped(m_x.data(), j, held[size_t(j)])};
        }
        s.x_masses.assign(m_x.begin(), m_x.begin() + long(n));
        s.a_masses.assign(m_dx.begin() + long(n), m_dx.begin() + long(2 * n));
    }
    long advance(double, double h, long substeps, const std::vector<double>& u) override {
        return m_model.advance(m_x.data(), u.data(), h, substeps);
    }
    bool finite() const override { return allFinite(m_x.data(), m_x.size()); }

private:
    ReferenceModel m_model;
    std::vector<double> m_x, m_dx;
};

}  // namespace

EngineStats runReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                               long lastSample) {
    const auto start = EngineClock::now();
    ReferencePlant model(plant);
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

}  // namespace vrths
