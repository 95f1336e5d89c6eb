#include "Plugin.h"

#include <dlfcn.h>

#include <set>
#include <stdexcept>

#include "models/Text.h"

namespace vrths {

void loadPlugin(const std::string& path) {
    static std::set<std::string> loaded;
    if (loaded.count(path)) return;
    // A bare file name would make dlopen search the library path: require a path.
    const std::string where = path.find('/') == std::string::npos ? "./" + path : path;
    void* handle = dlopen(where.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!handle) throw ConfigError("plugin", path, "cannot load: " + oneLine(dlerror(), 2 * kQuoteChars));
    auto entry = reinterpret_cast<vrths_plugin_register_fn>(dlsym(handle, "vrths_plugin_register"));
    if (!entry) throw ConfigError("plugin", path, "has no vrths_plugin_register entry point");
    int status = 0;
    try {
        status = entry(&ControllerRegistry::instance(), VRTHS_PLUGIN_API_VERSION);
    } catch (const std::exception& e) {
        throw ConfigError("plugin", path, "registration failed: " + oneLine(e.what(), 2 * kQuoteChars));
    }
    if (status != 0)
        throw ConfigError("plugin", path,
                          "registration returned " + std::to_string(status) + " (host plug-in API version " +
                              std::to_string(VRTHS_PLUGIN_API_VERSION) + ")");
    loaded.insert(path);  // the handle stays open for the life of the process
}

}  // namespace vrths
