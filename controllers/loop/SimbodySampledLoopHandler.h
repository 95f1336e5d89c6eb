#pragma once
// The one adapter between the sampled loop and Simbody: a periodic event
// handler firing at t_k = k*T_s (k = 0 included: Simbody's TimeStepper
// fires a periodic event at the initial time). At each event it realizes the
// state through Acceleration, reads the true plant quantities through
// `sense`, runs SampledLoop::onSample and writes every table's u[k]
// (SampledLoop::commands()) into the state through `hold` (discrete
// variables: the zero-order hold). After sample `lastSample`,
// or after a sample at which the loop asked to stop (an interlock, a stop
// request), it asks the time stepper to terminate.

#include <Simbody.h>

#include <functional>
#include <vector>

#include "SampledLoop.h"

namespace vrths {

class SimbodySampledLoopHandler : public SimTK::PeriodicEventHandler {
public:
    using Sense = std::function<PlantSample(const SimTK::State&)>;
    using Hold = std::function<void(SimTK::State&, const std::vector<double>&)>;

    SimbodySampledLoopHandler(const SimTK::System& system, double Ts, long lastSample, SampledLoop& loop,
                              Sense sense, Hold hold);

    void handleEvent(SimTK::State& state, SimTK::Real accuracy, bool& shouldTerminate) const override;

    long lastHandledSample() const { return m_last; }

private:
    const SimTK::System& m_system;
    double m_Ts;
    long m_lastSample;
    SampledLoop* m_loop;
    Sense m_sense;
    Hold m_hold;
    mutable long m_last = -1;
};

}  // namespace vrths
