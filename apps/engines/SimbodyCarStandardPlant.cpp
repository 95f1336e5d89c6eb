#include "SimbodyCarStandardPlant.h"

#include "SimbodyBuild.h"
#include "bridge/SupportPassage.h"
#include "bridge/VbiSubstructure.h"

using namespace SimTK;

namespace vrths {

std::vector<std::pair<std::string, double>> carStandardExtras(double xFront, const std::vector<double>& load,
                                                              const std::vector<double>& track,
                                                              const std::vector<double>& irregularity,
                                                              const std::vector<double>& midspans) {
    std::vector<std::pair<std::string, double>> e{{"x_vehicle", xFront}};
    for (int i = 0; i < 4; ++i) e.push_back({"F_I_" + std::to_string(i + 1), load[size_t(i)]});
    for (int i = 0; i < 4; ++i) e.push_back({"y_axle_" + std::to_string(i + 1), track[size_t(i)]});
    for (int i = 0; i < 4; ++i)
        e.push_back({"irregularity_" + std::to_string(i + 1), irregularity[size_t(i)]});
    const auto names = midspanColumns(int(midspans.size()));
    for (size_t s = 0; s < midspans.size(); ++s) e.push_back({names[s], midspans[s]});
    return e;
}

SimbodyCarStandardPlant::SimbodyCarStandardPlant(const PlantParams& plant, const ModalBridge& bridge,
                                                 const VbiParams& vbi, const TrackIrregularity& irregularity)
    : m_matter(m_system), m_forces(m_system), m_vbi(vbi), m_spans(bridge.numSpans()) {
    m_car = std::make_unique<SimbodyCar>(m_matter, plant.car);
    auto* coupling = new CarBridgeCoupling(m_forces, bridge, vbi, irregularity, plant);
    Force::Custom(m_forces, coupling);  // the force subsystem owns it
    auto* suspension = new CarSuspension(m_car->bodies(), plant.car, *coupling);
    Force::Custom(m_forces, suspension);
    coupling->setSuspension(*suspension);
    m_coupling = coupling;
    m_system.addEventHandler(new SupportPassageHandler(*coupling, supportPassageTimes(bridge, vbi)));
}

State SimbodyCarStandardPlant::makeInitialState() {
    requireConsistentSimbody();
    State state = m_system.realizeTopology();
    m_system.realizeModel(state);
    m_coupling->setErrorWeights(state);
    return state;
}

PlantSample SimbodyCarStandardPlant::sample(const State& state) const {
    const CarBridgeCoupling::Axles a = m_coupling->axles(state);
    PlantSample s;
    s.t = state.getTime();
    for (size_t j = 0; j < a.tableX.size(); ++j) {
        TableSample t;
        t.x_table = a.tableX[j];
        t.v_table = a.tableV[j];
        t.a_table = a.tableA[j];
        s.setTable(j, t);
    }
    s.x_masses.resize(6);
    s.a_masses.resize(6);
    double u[6];
    m_car->coordinates(state, s.x_masses.data(), u);
    m_car->accelerations(state, s.a_masses.data());
    std::vector<double> mid;
    for (int k = 0; k < m_spans; ++k) mid.push_back(m_coupling->midspanDeflection(state, k));
    s.extras = carStandardExtras(m_vbi.frontAt(s.t), a.load, a.track, a.irregularity, mid);
    return s;
}

}  // namespace vrths
