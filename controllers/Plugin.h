#pragma once
// Runtime controller plug-ins: the host's side of the C ABI of
// controllers/plugin/vrths_plugin.h. A plug-in is a shared object (PATH.so)
// exporting the C function vrths_plugin_entry, which returns its C table
// (abi_version, struct_size, the registration, the instance's functions);
// `--plugin PATH.so` (repeatable, on any command) loads it before the options
// are parsed, so the controller it registers and its parameters are usable
// like built-ins. Nothing of vrths's C++ crosses dlopen: the host turns the
// table into a ControllerInfo (checked by validateControllerInfo, as a
// built-in's) whose factory builds a Controller calling the C functions.
// C++ plug-ins use the header-only wrapper controllers/plugin/vrths_plugin.hpp;
// controllers/plugins/extrapolation is the template.

#include <string>

#include "Controller.h"
#include "plugin/vrths_plugin.h"

namespace vrths {

/// The smallest table (struct_size) of ABI version VRTHS_PLUGIN_ABI_VERSION
/// the host accepts: every field up to check_reference.
constexpr uint32_t kMinPluginTableSize = uint32_t(sizeof(vrths_plugin));

/// The registration of a plug-in's table, read from `path` (for messages).
/// Throws ConfigError "--plugin PATH: ABI version A, this vrths speaks B" when
/// the table's abi_version is not the host's, "--plugin PATH: its table is N
/// bytes, ..." when struct_size is smaller than kMinPluginTableSize, and
/// ConfigError("plugin", path, ..) when create, destroy or update is missing.
/// The registration itself is checked by ControllerRegistry::add
/// (validateControllerInfo). A numeric default is respelled in the exact
/// format (models/Numbers.h); a tunable that names a declared key, or
/// KEY.pair_hz / .pair_zeta / .real_hz, gets its get and set (Tunable.h).
/// The table is copied: table may go once this returns (its strings and the
/// functions stay the library's).
ControllerInfo pluginControllerInfo(const vrths_plugin* table, const std::string& path);

/// Loads a plug-in; throws ConfigError if the file cannot be loaded, lacks
/// the entry point, returns no table, or its table or registration is
/// refused (pluginControllerInfo, ControllerRegistry::add). Loading the same
/// path twice is a no-op.
void loadPlugin(const std::string& path);

}  // namespace vrths
