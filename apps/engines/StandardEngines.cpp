// The standard vehicle-bridge models on either engine (StandardEngine.h).
#include <vector>

#include "CarEngines.h"
#include "Engines.h"
#include "SimbodyCarStandardPlant.h"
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
        s.extras = carStandardExtras(m_vbi.frontAt(t), out.axleLoad, out.axleTrack, out.irregularity, mid);
    }

private:
    int m_spans;
};

}  // namespace

EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    if (plant.isCar()) return runCarStandardEngine(engine, plant, setup, loop, lastSample);
    return runStandardModel<QuarterStandardPlant, SimbodyStandardPlant>(engine, plant, setup, loop,
                                                                        lastSample);
}

EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    return runStandardModel<CarStandardPlant, SimbodyCarStandardPlant>(engine, plant, setup, loop,
                                                                       lastSample);
}

}  // namespace vrths
