// The standard vehicle-bridge model on either engine: the bridge
// discretized at T_s, then the Eigen model (StandardVbiModel, RK4 substeps
// for the bridge's highest mode) under runFixedStepLoop, or the Simbody model
// (SimbodyStandardPlant) under runSimbodyLoop; the loop's commands are
// ignored.
#include <algorithm>
#include <cmath>
#include <vector>

#include "Engines.h"
#include "FixedStepLoop.h"
#include "SimbodyLoop.h"
#include "SimbodyStandardPlant.h"
#include "bridge/StandardVbiModel.h"
#include "bridge/VbiSubstructure.h"

namespace vrths {

namespace {

/// Any specimen on the bridge, every platen on the track: StandardVbiModel
/// from rest. Its columns: standardExtras (SimbodyStandardPlant.h).
class StandardPlant final : public FixedStepPlant {
public:
    StandardPlant(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                  const PlantParams& plant)
        : m_model(bridge, vbi, irregularity, plant),
          m_vbi(vbi),
          m_x(Eigen::VectorXd::Zero(m_model.size())),
          m_dx(m_model.size()),
          m_spans(bridge.numSpans()) {}

    void sample(long, double t, const std::vector<double>&, PlantSample& s) override {
        StandardVbiModel::Outputs& out = m_out;
        m_model.derivative(t, m_x, m_dx, &out);
        s.t = t;
        s.tables.resize(size_t(m_model.numTables()));
        for (size_t j = 0; j < s.tables.size(); ++j)
            s.table(j) = {out.tableX[j], out.tableV[j], out.tableA[j]};
        s.x_masses.resize(size_t(m_model.numCoordinates()));
        for (int c = 0; c < m_model.numCoordinates(); ++c) s.x_masses[size_t(c)] = m_model.coordinate(m_x, c);
        s.a_masses = out.acceleration;
        m_midspans.resize(size_t(m_spans));
        for (int j = 0; j < m_spans; ++j) m_midspans[size_t(j)] = m_model.midspan(m_x, j);
        s.extras = standardExtras(m_vbi, t, out.axleLoad, out.axleTrack, out.irregularity, m_midspans,
                                  out.trainCarbodyAccMax);
    }
    long advance(double t, double h, long substeps, const std::vector<double>&) override {
        m_model.advance(t, m_x, h, substeps);
        return 0;
    }
    bool finite() const override { return m_x.allFinite(); }

private:
    StandardVbiModel m_model;
    VbiParams m_vbi;
    Eigen::VectorXd m_x, m_dx;  // the state and its derivative at the last sample
    int m_spans;
    StandardVbiModel::Outputs m_out;
    std::vector<double> m_midspans;
};

/// RK4 substeps per sample for a model with the bridge: at least
/// engine.substeps, and enough for the bridge's highest mode (RK4 is stable
/// for |lambda| h < 2.8; with 10 modes per 66 m span reference.substeps = 4
/// suffices, 40 modes need ~10 per 1 ms sample).
long bridgeSubsteps(const ModalBridge& bridge, const EngineParams& engine) {
    double omegaMax = 0;
    for (double f : bridge.naturalFrequenciesHz()) omegaMax = std::max(omegaMax, 2 * M_PI * f);
    return std::max(engine.substeps, long(std::ceil(omegaMax * engine.samplePeriod() / 2.0)));
}

}  // namespace

std::vector<std::pair<std::string, double>> standardExtras(
    const VbiParams& vbi, double t, const std::vector<double>& load, const std::vector<double>& track,
    const std::vector<double>& irregularity, const std::vector<double>& midspans, double trainCarbodyAccMax) {
    const std::vector<std::string> names =
        vbiColumns(int(load.size()), int(midspans.size()), vbi.train == TrainKind::Vehicles);
    std::vector<double> values{vbi.positionAt(t)};
    for (const auto* v : {&load, &track, &irregularity, &midspans})
        values.insert(values.end(), v->begin(), v->end());
    values.push_back(trainCarbodyAccMax);  // named with train = vehicles only
    std::vector<std::pair<std::string, double>> e;
    for (size_t i = 0; i < names.size(); ++i) e.push_back({names[i], values[i]});
    return e;
}

EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    const double Ts = engine.samplePeriod();
    const ModalBridge bridge(setup.bridge, Ts);
    const TrackIrregularity irregularity(setup.irregularity);
    if (engine.engine != "simbody") {
        StandardPlant model(bridge, setup.vbi, irregularity, plant);
        return runFixedStepLoop(model, engine.engine, Ts, bridgeSubsteps(bridge, engine), loop, lastSample,
                                start);
    }
    SimbodyStandardPlant model(plant, bridge, setup.vbi, irregularity);
    return runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [](SimTK::State&, const std::vector<double>&) {}, start);
}

}  // namespace vrths
