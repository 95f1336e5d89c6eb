#pragma once
// Small builders for the ParamSpec declarations of the controllers (one
// place, used by every controller's parameter list).
#include <string>
#include <vector>

#include "models/Config.h"

namespace vrths {

inline ParamSpec realParam(const std::string& key, const std::string& def, const std::string& unit,
                           const std::string& help, ParamCheck check = ParamCheck::Positive) {
    ParamSpec s;
    s.key = key;
    s.type = ParamType::Real;
    s.defaultValue = def;
    s.unit = unit;
    s.help = help;
    s.check = check;
    return s;
}

inline ParamSpec textParam(const std::string& key, const std::string& def, const std::string& unit,
                           const std::string& help) {
    ParamSpec s = realParam(key, def, unit, help, ParamCheck::NonEmpty);
    s.type = ParamType::Text;
    return s;
}

inline ParamSpec flagParam(const std::string& key, const std::string& def, const std::string& help) {
    ParamSpec s = realParam(key, def, "-", help, ParamCheck::None);
    s.type = ParamType::Choice;
    s.choices = {"on", "off"};
    return s;
}

/// Appends the specs of b to a (a shared list, e.g. model.*, goes into
/// several controllers' declarations; re-declaring a key is harmless).
inline std::vector<ParamSpec> concatSpecs(std::vector<ParamSpec> a, const std::vector<ParamSpec>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

}  // namespace vrths
