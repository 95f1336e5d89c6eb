#pragma once
// The standard model's run on either engine, the same for the quarter
// vehicle and the car: the bridge discretized at T_s, then the Eigen model
// (a FixedStepPlant, RK4 substeps for the bridge's highest mode) under
// runFixedStepLoop, or the Simbody model under runSimbodyLoop. The two
// models stay two implementations; only this choice is shared.

#include "FixedStepLoop.h"
#include "SimbodyLoop.h"

namespace vrths {

/// An Eigen bridge model (StandardVbiModel: Model(bridge,
/// vbi, irregularity, plant), size(), advance(t, s, h, substeps)) as a
/// FixedStepPlant from rest, but for its sample(); the commands are ignored.
template <class Model>
class BridgeModelPlant : public FixedStepPlant {
public:
    BridgeModelPlant(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                     const PlantParams& plant)
        : m_model(bridge, vbi, irregularity, plant),
          m_vbi(vbi),
          m_x(Eigen::VectorXd::Zero(m_model.size())),
          m_dx(m_model.size()) {}
    long advance(double t, double h, long substeps, const std::vector<double>&) override {
        m_model.advance(t, m_x, h, substeps);
        return 0;
    }
    bool finite() const override { return m_x.allFinite(); }

protected:
    Model m_model;
    VbiParams m_vbi;
    Eigen::VectorXd m_x, m_dx;  // the state and its derivative at the last sample
};

/// The extras of the standard models, in order: x_vehicle (the first
/// wheel set's axle), each wheel set's axle load R [N], track y [m] and
/// irregularity z [m] (one wheel set: F_I, y_ref, irregularity; several:
/// F_I_1.., y_axle_1.., irregularity_1..), midspan_1..K [m].
std::vector<std::pair<std::string, double>> standardExtras(double xVehicle, const std::vector<double>& load,
                                                           const std::vector<double>& track,
                                                           const std::vector<double>& irregularity,
                                                           const std::vector<double>& midspans);

/// EigenModel(bridge, vbi, irregularity, plant), a FixedStepPlant;
/// SimbodyModel(plant, bridge, vbi, irregularity) with updSystem(),
/// makeInitialState() and sample(state). The loop's commands are ignored.
template <class EigenModel, class SimbodyModel>
EngineStats runStandardModel(const EngineParams& engine, const PlantParams& plant,
                             const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    const double Ts = engine.samplePeriod();
    const ModalBridge bridge(setup.bridge, Ts);
    const TrackIrregularity irregularity(setup.irregularity);
    if (engine.engine != "simbody") {
        EigenModel model(bridge, setup.vbi, irregularity, plant);
        return runFixedStepLoop(model, engine.engine, Ts, bridgeSubsteps(bridge, engine), loop, lastSample,
                                start);
    }
    EngineStats stats;
    stats.engine = engine.engine;
    SimbodyModel model(plant, bridge, setup.vbi, irregularity);
    runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [](SimTK::State&, const std::vector<double>&) {}, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

}  // namespace vrths
