#include "SimbodySampledLoopHandler.h"

#include <cmath>

namespace vrths {

SimbodySampledLoopHandler::SimbodySampledLoopHandler(const SimTK::System& system, double Ts, long lastSample,
                                                     SampledLoop& loop, Sense sense, Hold hold)
    : SimTK::PeriodicEventHandler(Ts),
      m_system(system),
      m_Ts(Ts),
      m_lastSample(lastSample),
      m_loop(&loop),
      m_sense(std::move(sense)),
      m_hold(std::move(hold)) {}

void SimbodySampledLoopHandler::handleEvent(SimTK::State& state, SimTK::Real, bool& shouldTerminate) const {
    const long k = std::lround(state.getTime() / m_Ts);
    if (k <= m_last) return;  // never run a sample twice
    m_system.realize(state, SimTK::Stage::Acceleration);
    PlantSample s = m_sense(state);
    s.t = double(k) * m_Ts;  // the nominal sample instant
    m_loop->onSample(k, s);
    m_hold(state, m_loop->commands());
    m_last = k;
    // The last sample, or the loop tripped an interlock or was interrupted.
    shouldTerminate = k >= m_lastSample || m_loop->stopRequested();
}

}  // namespace vrths
