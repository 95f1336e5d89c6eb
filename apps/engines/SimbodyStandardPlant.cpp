#include "SimbodyStandardPlant.h"

#include "SimbodyBuild.h"
#include "SimbodyCar.h"
#include "SimbodyPlant.h"
#include "StandardEngine.h"
#include "bridge/SupportPassage.h"

using namespace SimTK;

namespace vrths {

namespace {

/// The quarter vehicle's primary suspension on the track's wheel set: F =
/// k_1 (x_w - x_1) + c_1 (x_w' - x_1') upward on the first mass.
class QuarterPrimary : public Force::Custom::Implementation {
public:
    QuarterPrimary(MobilizedBody first, double k, double c, const WheelsetMotion& motion)
        : m_first(first), m_k(k), m_c(c), m_motion(motion) {}
    void wheelsetForces(const State& s, const double* x, const double* v, double* F) const {
        F[0] = m_k * (x[0] - m_first.getOneQ(s, 0)) + m_c * (v[0] - m_first.getOneU(s, 0));
    }
    void calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const override {
        double x, v, F;
        m_motion.wheelsets(s, &x, &v);
        wheelsetForces(s, &x, &v, &F);
        m_first.applyForceToBodyPoint(s, Vec3(0), Vec3(F, 0, 0), bodyForces);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

private:
    MobilizedBody m_first;
    double m_k, m_c;
    const WheelsetMotion& m_motion;
};

}  // namespace

struct SimbodyStandardPlant::Specimen {
    std::vector<MobilizedBody::Slider> chain;
    std::unique_ptr<SimbodyCar> car;
    int numCoordinates = 0;
    void coordinates(const State& s, double* q, double* u) const {
        if (car) return car->coordinates(s, q, u);
        for (size_t i = 0; i < chain.size(); ++i)
            q[i] = chain[i].getOneQ(s, 0), u[i] = chain[i].getOneU(s, 0);
    }
    void accelerations(const State& s, double* udot) const {
        if (car) return car->accelerations(s, udot);
        for (size_t i = 0; i < chain.size(); ++i) udot[i] = chain[i].getOneUDot(s, 0);
    }
};

SimbodyStandardPlant::SimbodyStandardPlant(const PlantParams& plant, const ModalBridge& bridge,
                                           const VbiParams& vbi, const TrackIrregularity& irregularity)
    : m_matter(m_system),
      m_forces(m_system),
      m_specimen(new Specimen),
      m_vbi(vbi),
      m_spans(bridge.numSpans()) {
    const SpecimenDescription d = describeSpecimen(plant);
    m_specimen->numCoordinates = d.numCoordinates();
    auto* coupling = new BridgeCoupling(m_forces, d, bridge, vbi, irregularity);
    Force::Custom(m_forces, coupling);  // the force subsystem owns it
    m_coupling = coupling;
    if (plant.isCar()) {
        m_specimen->car = std::make_unique<SimbodyCar>(m_matter, plant.car);
        auto* suspension = new CarSuspension(m_specimen->car->bodies(), plant.car, *coupling);
        Force::Custom(m_forces, suspension);
        coupling->setWheelsetForces([suspension](const State& s, const double* x, const double* v,
                                                 double* F) { suspension->primaryForces(s, x, v, F); });
    } else {
        const int N = plant.numMasses();
        m_specimen->chain = addSprungChain(m_matter, m_forces, plant.vehicle, N, nullptr);
        if (N > 0) {
            auto* primary = new QuarterPrimary(m_specimen->chain[0], plant.vehicle.stiffnesses[0],
                                               plant.vehicle.dampings[0], *coupling);
            Force::Custom(m_forces, primary);
            coupling->setWheelsetForces([primary](const State& s, const double* x, const double* v,
                                                  double* F) { primary->wheelsetForces(s, x, v, F); });
        }
    }
    m_system.addEventHandler(new SupportPassageHandler(*coupling, supportPassageTimes(bridge, vbi)));
}

SimbodyStandardPlant::~SimbodyStandardPlant() = default;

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
    for (size_t j = 0; j < a.tableX.size(); ++j) {
        TableSample t;
        t.x_table = a.tableX[j];
        t.v_table = a.tableV[j];
        t.a_table = a.tableA[j];
        s.setTable(j, t);
    }
    const size_t n = size_t(m_specimen->numCoordinates);
    s.x_masses.resize(n);
    s.a_masses.resize(n);
    std::vector<double> u(n);
    m_specimen->coordinates(state, s.x_masses.data(), u.data());
    m_specimen->accelerations(state, s.a_masses.data());
    std::vector<double> mid;
    for (int k = 0; k < m_spans; ++k) mid.push_back(m_coupling->midspanDeflection(state, k));
    s.extras = standardExtras(m_vbi.positionAt(s.t), a.load, a.track, a.irregularity, mid);
    if (m_vbi.train == TrainKind::Vehicles) s.extras.push_back({"a_train_carbody_max", a.trainCarbodyAccMax});
    return s;
}

}  // namespace vrths
