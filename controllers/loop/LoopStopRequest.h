#pragma once
// LoopStopRequest: how a part the sampled loop calls at a sample (a
// reference source: a link's watchdog, a peer that ended the trial) ends the
// run at this very sample with a stop record of its own. The loop catches
// it like any other failure of the reference: row k is recorded with
// reference() as x_ref, the previous command stays held, and the run ends
// with stop() as its record (status Interlock, or Ok for a peer that ended
// the run as agreed).

#include <stdexcept>
#include <utility>

#include "Interlock.h"

namespace vrths {

class LoopStopRequest : public std::runtime_error {
public:
    LoopStopRequest(LoopStop stop, double reference)
        : std::runtime_error(stop.message), m_stop(std::move(stop)), m_reference(reference) {}
    const LoopStop& stop() const { return m_stop; }
    /// The x_ref recorded in the stop's row [m].
    double reference() const { return m_reference; }

private:
    LoopStop m_stop;
    double m_reference;
};

}  // namespace vrths
