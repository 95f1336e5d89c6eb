// The standard vehicle-bridge models on either engine (StandardEngine.h).
#include <vector>

#include "Engines.h"
#include "SimbodyStandardPlant.h"
#include "StandardEngine.h"
#include "bridge/StandardVbiModel.h"
#include "bridge/VbiSubstructure.h"

namespace vrths {

namespace {

/// Any specimen on the bridge, every platen on the track: StandardVbiModel.
/// Its columns: standardExtras (StandardEngine.h).
class StandardPlant final : public BridgeModelPlant<StandardVbiModel> {
public:
    StandardPlant(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                  const PlantParams& plant)
        : BridgeModelPlant(bridge, vbi, irregularity, plant), m_spans(bridge.numSpans()) {}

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
        s.extras =
            standardExtras(m_vbi.positionAt(t), out.axleLoad, out.axleTrack, out.irregularity, m_midspans);
        if (m_vbi.train == TrainKind::Vehicles)
            s.extras.push_back({"a_train_carbody_max", out.trainCarbodyAccMax});
    }

private:
    int m_spans;
    StandardVbiModel::Outputs m_out;
    std::vector<double> m_midspans;
};

}  // namespace

std::vector<std::pair<std::string, double>> standardExtras(double xVehicle, const std::vector<double>& load,
                                                           const std::vector<double>& track,
                                                           const std::vector<double>& irregularity,
                                                           const std::vector<double>& midspans) {
    std::vector<std::pair<std::string, double>> e{{"x_vehicle", xVehicle}};
    const size_t K = load.size();
    // One wheel set: the quarter vehicle's names; several: numbered from 1.
    auto name = [K](const char* one, const char* stem, size_t i) {
        return K == 1 ? std::string(one) : stem + std::to_string(i + 1);
    };
    for (size_t i = 0; i < K; ++i) e.push_back({name("F_I", "F_I_", i), load[i]});
    for (size_t i = 0; i < K; ++i) e.push_back({name("y_ref", "y_axle_", i), track[i]});
    for (size_t i = 0; i < K; ++i) e.push_back({name("irregularity", "irregularity_", i), irregularity[i]});
    const auto names = midspanColumns(int(midspans.size()));
    for (size_t s = 0; s < midspans.size(); ++s) e.push_back({names[s], midspans[s]});
    return e;
}

EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    return runStandardModel<StandardPlant, SimbodyStandardPlant>(engine, plant, setup, loop, lastSample);
}

}  // namespace vrths
