#include <stdexcept>

#include "Controller.h"

namespace vrths {

ControllerRegistry& ControllerRegistry::instance() {
    static ControllerRegistry registry;
    return registry;
}

ControllerRegistry::ControllerRegistry() { registerBuiltinControllers(*this); }

void ControllerRegistry::add(ControllerInfo info) {
    if (find(info.name)) throw std::runtime_error("controller '" + info.name + "' is registered twice");
    for (const auto& p : info.parameters) declareParameter(p);
    m_infos.push_back(std::move(info));
}

const ControllerInfo* ControllerRegistry::find(const std::string& name) const {
    for (const auto& i : m_infos)
        if (i.name == name) return &i;
    return nullptr;
}

std::unique_ptr<Controller> ControllerRegistry::create(const std::string& name,
                                                       const ControllerContext& ctx) const {
    const ControllerInfo* info = find(name);
    if (!info) {
        std::string names;
        for (const auto& i : m_infos) names += (names.empty() ? "" : ", ") + i.name;
        throw ConfigError("controller", name, "unknown controller (registered: " + names + ")");
    }
    return info->factory(ctx);
}

}  // namespace vrths
