#include "ExitStatus.h"

#include <cmath>

#include "controllers/loop/Interrupt.h"
#include "models/Config.h"
#include "models/Text.h"

namespace vrths {

ExitStatus exitStatusFor(RunStatus status) {
    switch (status) {
        case RunStatus::Ok:
            return kExitOk;
        case RunStatus::Interlock:
            return kExitStopped;
        case RunStatus::Interrupted:
            return ExitStatus(128 + (interruptSignal() ? interruptSignal() : 2));  // as a shell reports it
        case RunStatus::BadInput:
            return kExitBadInput;
        default:
            return kExitError;
    }
}

ExitStatus exitStatusOf(double code) {
    // Any number a file holds: no cast before the check.
    return code >= 0 && code <= 255 && code == std::floor(code) ? ExitStatus(int(code)) : kExitError;
}

Failure failureOf(const std::exception& e) {
    if (dynamic_cast<const ConfigError*>(&e)) return {kExitBadInput, "vrths: " + oneLine(e.what())};
    return {kExitError, "vrths: error: " + oneLine(e.what())};
}

}  // namespace vrths
