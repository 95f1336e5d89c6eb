#include "AllParameters.h"

#include "Batch.h"
#include "Excitation.h"
#include "apps/link/LinkParams.h"
#include "bridge/BridgeParams.h"
#include "bridge/SeismicData.h"
#include "controllers/Controller.h"

namespace vrths {

void declareAllParameters() {
    static const bool declared = [] {
        ControllerRegistry::instance();  // the built-in controllers declare theirs (model.*, outer.*, ...)
        declareBridgeParameters();       // bridge.*, irregularity*, the vbi run's keys
        declareSweepParameters();        // sweep.save
        for (const ParamSpec& s : seismicParameterSpecs()) declareParameter(s);             // seismic.*
        for (const ParamSpec& s : ExcitationParams::params().specs()) declareParameter(s);  // excite.*
        for (const ParamSpec& s : linkParameterSpecs())
            declareParameter(s);  // realtime*, link.*, openfresco.*
        return true;
    }();
    (void)declared;
}

std::vector<UnreadKey> unreadKeys(const Config& cfg) {
    std::vector<UnreadKey> unread;
    const auto has = [&cfg](const std::string& key) { return cfg.has(key); };
    // The keys named and those under prefix, unless key = value.
    const auto unreadUnless = [&](std::vector<std::string> keys, const std::string& prefix,
                                  const std::string& key, const std::string& value) {
        if (!has(key) || cfg.getString(key) == value) return;
        for (const ParamSpec& s : parameterSpecs())
            if (s.key.rfind(prefix, 0) == 0) keys.push_back(s.key);
        for (const std::string& k : keys)
            if (has(k)) unread.push_back({k, key, "only " + key + " = " + value + " reads it"});
    };
    unreadUnless({"tables"}, "car.", "specimen", "car");
    unreadUnless({}, "spring.", "specimen", "spring");
    unreadUnless({}, "benchmark.", "actuator.model", "benchmark");
    if (has("realtime") && !cfg.getFlag("realtime") &&
        !(has("link.mode") && cfg.getString("link.mode") == "realtime"))
        for (const char* key : {"realtime.priority", "realtime.overrun"})
            if (has(key)) unread.push_back({key, "realtime", "only realtime = on, the paced run, reads it"});
    if (has("train.physical_axle") && has("specimen") && cfg.getString("specimen") == "car")
        unread.push_back(
            {"train.physical_axle", "specimen", "the car's four axles are the consist's physical ones"});
    if (has("load.force") && has("load") && cfg.getString("load") != "moving-force")
        unread.push_back({"load.force", "load", "only load = moving-force reads it"});
    return unread;
}

}  // namespace vrths
