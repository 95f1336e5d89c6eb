// The standard vehicle-bridge models on either engine (StandardEngine.h).
#include <vector>

#include "CarEngines.h"
#include "Engines.h"
#include "SimbodyCarStandardPlant.h"
#include "SimbodyStandardPlant.h"
#include "StandardEngine.h"
#include "bridge/StandardVbiModel.h"
#include "bridge/VbiSubstructure.h"

namespace vrths {

namespace {

/// Any specimen on the bridge, every platen on the track: StandardVbiModel.
/// The quarter vehicle's columns: F_I, y_ref, irregularity of its one axle;
/// the car's: carStandardExtras (per axle).
class StandardPlant final : public BridgeModelPlant<StandardVbiModel> {
public:
    StandardPlant(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                  const PlantParams& plant)
        : BridgeModelPlant(bridge, vbi, irregularity, plant),
          m_car(plant.isCar()),
          m_spans(bridge.numSpans()) {}

    void sample(long, double t, const std::vector<double>&, PlantSample& s) override {
        StandardVbiModel::Outputs& out = m_out;
        m_model.derivative(t, m_x, m_dx, &out);
        s.t = t;
        for (int j = 0; j < m_model.numTables(); ++j) {
            TableSample tj;
            tj.x_table = out.tableX[size_t(j)];
            tj.v_table = out.tableV[size_t(j)];
            tj.a_table = out.tableA[size_t(j)];
            s.setTable(size_t(j), tj);
        }
        s.x_masses.resize(size_t(m_model.numCoordinates()));
        for (int c = 0; c < m_model.numCoordinates(); ++c) s.x_masses[size_t(c)] = m_model.coordinate(m_x, c);
        s.a_masses = out.acceleration;
        m_midspans.resize(size_t(m_spans));
        for (int j = 0; j < m_spans; ++j) m_midspans[size_t(j)] = m_model.midspan(m_x, j);
        if (m_car) {
            s.extras = carStandardExtras(m_vbi.frontAt(t), out.axleLoad, out.axleTrack, out.irregularity,
                                         m_midspans);
        } else {
            s.extras = {{"x_vehicle", m_vbi.positionAt(t)},
                        {"F_I", out.axleLoad[0]},
                        {"y_ref", out.tableX[0]},
                        {"irregularity", out.irregularity[0]}};
            const std::vector<std::string> names = midspanColumns(m_spans);
            for (size_t j = 0; j < names.size(); ++j) s.extras.push_back({names[j], m_midspans[j]});
        }
        if (m_vbi.train == TrainKind::Vehicles)
            s.extras.push_back({"a_train_carbody_max", out.trainCarbodyAccMax});
    }

private:
    bool m_car;
    int m_spans;
    StandardVbiModel::Outputs m_out;
    std::vector<double> m_midspans;
};

}  // namespace

EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    if (plant.isCar()) return runCarStandardEngine(engine, plant, setup, loop, lastSample);
    return runStandardModel<StandardPlant, SimbodyStandardPlant>(engine, plant, setup, loop, lastSample);
}

EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    return runStandardModel<StandardPlant, SimbodyCarStandardPlant>(engine, plant, setup, loop, lastSample);
}

}  // namespace vrths
