#include "SimbodyStandardPlant.h"

#include "SimbodyBuild.h"
#include "bridge/SupportPassage.h"
#include "forces/SpecimenSuspension.h"

using namespace SimTK;

namespace vrths {

SimbodyStandardPlant::SimbodyStandardPlant(const PlantParams& plant, const ModalBridge& bridge,
                                           const VbiParams& vbi, const TrackIrregularity& irregularity)
    : m_matter(m_system), m_forces(m_system), m_vbi(vbi), m_spans(bridge.numSpans()) {
    const SpecimenDescription d = describeSpecimen(plant);
    m_specimen = std::make_unique<SimbodySpecimen>(m_matter, d);
    m_coupling = new BridgeCoupling(m_forces, d, bridge, vbi, irregularity);
    Force::Custom(m_forces, m_coupling);  // the force subsystem owns it
    if (!d.elements.empty()) {
        auto* suspension = new SpecimenSuspension(*m_specimen, d, *m_coupling);
        Force::Custom(m_forces, suspension);
        m_coupling->setWheelsetForces([suspension](const State& s, const double* x, const double* v,
                                                   double* F) { suspension->wheelsetForces(s, x, v, F); });
    }
    m_system.addEventHandler(new SupportPassageHandler(*m_coupling, supportPassageTimes(bridge, vbi)));
}

State SimbodyStandardPlant::makeInitialState() {
    requireConsistentSimbody();  // a mismatch would crash in realizeTopology()
    State state = m_system.realizeTopology();
    m_system.realizeModel(state);
    m_coupling->setErrorWeights(state);
    return state;
}

PlantSample SimbodyStandardPlant::sample(const State& state) const {
    const BridgeCoupling::Axles a = m_coupling->axles(state);
    PlantSample s;
    s.t = state.getTime();
    s.tables.resize(a.tableX.size());
    for (size_t j = 0; j < s.tables.size(); ++j) s.table(j) = {a.tableX[j], a.tableV[j], a.tableA[j]};
    const size_t n = size_t(m_specimen->numCoordinates());
    s.x_masses.resize(n);
    s.a_masses.resize(n);
    std::vector<double> u(n);
    m_specimen->coordinates(state, s.x_masses.data(), u.data());
    m_specimen->accelerations(state, s.a_masses.data());
    std::vector<double> mid;
    for (int k = 0; k < m_spans; ++k) mid.push_back(m_coupling->midspanDeflection(state, k));
    s.extras = standardExtras(m_vbi, s.t, a.load, a.track, a.irregularity, mid, a.trainCarbodyAccMax);
    return s;
}

}  // namespace vrths
