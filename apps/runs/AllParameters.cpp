#include "AllParameters.h"

#include "Batch.h"
#include "Excitation.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"

namespace vrths {

void declareAllParameters() {
    static const bool declared = [] {
        ControllerRegistry::instance();  // the built-in controllers declare theirs (model.*, outer.*, ...)
        declareBridgeParameters();       // bridge.*, irregularity*, the vbi run's keys
        declareSweepParameters();        // sweep.save
        for (const ParamSpec& s : excitationParameterSpecs()) declareParameter(s);
        return true;
    }();
    (void)declared;
}

}  // namespace vrths
