#pragma once
// Runtime controller plug-ins. A plug-in is a shared library (PATH.so) that
// defines the one C-linkage entry point below; `--plugin PATH.so` (repeatable,
// on any command) loads it before the options are parsed, so the
// controllers it registers and their parameters are usable like built-ins.
//
//   extern "C" int vrths_plugin_register(vrths::ControllerRegistry* registry,
//                                        int apiVersion);
//
// It registers its controllers with registry->add(...) and returns 0 (any
// other value is reported as a failed load). apiVersion is
// VRTHS_PLUGIN_API_VERSION of the host; a plug-in built against another
// version should return non-zero. The plug-in links against nothing of vrths:
// it resolves the registry's symbols from the host binary (built with
// ENABLE_EXPORTS). See controllers/plugins/extrapolation for a template.

#include <string>

#include "Controller.h"

// 2: Controller gained signalNames() and signalValues() (a new vtable layout).
// 3: ControllerContext holds the table's knowledge only (table, specimen on
//    request); ControllerInfo gained tunables and usesSpecimen;
//    ReferenceSource gained previewKnown (models/Signals.h).
// 4: ControllerInfo gained multiFactory (a MultiChannelController of several
//    tables); ReferenceSource gained channels(), references() and
//    previewKnownOf() (the car's tables, docs/CONTROLLERS.md "Several tables").
#define VRTHS_PLUGIN_API_VERSION 4

extern "C" {
typedef int (*vrths_plugin_register_fn)(vrths::ControllerRegistry* registry, int apiVersion);
}

namespace vrths {

/// Loads a plug-in; throws ConfigError("plugin", path, reason) if the file
/// cannot be loaded, lacks the entry point, or its registration fails.
/// Loading the same path twice is a no-op.
void loadPlugin(const std::string& path);

}  // namespace vrths
