// The standard vehicle-bridge models on either engine (StandardEngine.h).
#include <vector>

#include "CarEngines.h"
#include "Engines.h"
#include "SimbodyStandardPlant.h"
#include "StandardEngine.h"
#include "bridge/CarStandardModel.h"
#include "bridge/StandardVbiModel.h"
#include "bridge/VbiSubstructure.h"

namespace vrths {

namespace {

/// The quarter vehicle on the bridge, its wheel on the track: StandardVbiModel.
class QuarterStandardPlant final : public BridgeModelPlant<StandardVbiModel> {
public:
    QuarterStandardPlant(const ModalBridge& bridge, const VbiParams& vbi,
                         const TrackIrregularity& irregularity, const PlantParams& plant)
        : BridgeModelPlant(bridge, vbi, irregularity, plant),
          m_masses(plant.numMasses()),
          m_names(midspanColumns(bridge.numSpans())) {}

    void sample(long, double t, const std::vector<double>&, PlantSample& s) override {
        StandardVbiModel::Outputs out;
        m_model.derivative(t, m_x, m_dx, &out);
        const int n = m_model.numModes();
        s.t = t;
        s.x_table = out.wheelX;
        s.v_table = out.wheelV;
        s.a_table = out.wheelA;
        s.x_masses.resize(size_t(m_masses));
        s.a_masses.resize(size_t(m_masses));
        for (int i = 0; i < m_masses; ++i) {
            s.x_masses[size_t(i)] = m_x[2 * n + 2 * i];
            s.a_masses[size_t(i)] = m_dx[2 * n + 2 * i + 1];
        }
        s.extras = {{"x_vehicle", m_vbi.positionAt(t)},
                    {"F_I", out.contactForce},
                    {"y_ref", out.wheelX},
                    {"irregularity", out.irregularity}};
        for (size_t j = 0; j < m_names.size(); ++j)
            s.extras.push_back({m_names[j], m_model.midspan(m_x, int(j))});
        if (m_vbi.train == TrainKind::Vehicles)
            s.extras.push_back({"a_train_carbody_max", out.trainCarbodyAccMax});
    }

private:
    int m_masses;
    std::vector<std::string> m_names;  // midspan_1..K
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
        s.extras = standardExtras(m_vbi.frontAt(t), out.axleLoad, out.axleTrack, out.irregularity, mid);
    }

private:
    int m_spans;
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
    if (plant.isCar()) return runCarStandardEngine(engine, plant, setup, loop, lastSample);
    return runStandardModel<QuarterStandardPlant, SimbodyStandardPlant>(engine, plant, setup, loop,
                                                                        lastSample);
}

EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    return runStandardModel<CarStandardPlant, SimbodyStandardPlant>(engine, plant, setup, loop, lastSample);
}

}  // namespace vrths
