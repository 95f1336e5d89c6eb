#pragma once
// Which Simbody this binary runs with, so that timings can be compared
// (`vrths --version`, `vrths bench`, metrics.json's engine_build and
// simbody_version; docs/OUTPUTS.md; the builds: docs/PERFORMANCE.md, "The
// fast Simbody"). vrths must be compiled with NDEBUG exactly when the loaded
// SimTKcommon was (StateImpl.h's layout depends on it): the configure checks
// the library it links, requireConsistentSimbody() the one the dynamic loader
// actually gave (LD_LIBRARY_PATH, another prefix).

#include <string>

namespace vrths {

struct SimbodyBuild {
    std::string build;    ///< configure's name: debian-binary, release-from-source (or debug-from-source)
    std::string version;  ///< the loaded SimTKcommon's version, e.g. "3.7.0"
    bool libraryNdebug = false;  ///< the loaded SimTKcommon was built with NDEBUG (its About key "debug")
    bool codeNdebug = false;     ///< vrths itself was compiled with NDEBUG
    std::string library;         ///< file of the loaded SimTKcommon ("" if the loader does not say)

    bool consistent() const { return libraryNdebug == codeNdebug; }
    /// One line: "Simbody 3.7.0, release-from-source (built with NDEBUG), /opt/.../libSimTKcommon.so.3.7".
    std::string describe() const;
};

/// The build this process runs with (read once).
const SimbodyBuild& simbodyBuild();

/// Throws std::runtime_error naming both sides when the loaded SimTKcommon
/// and vrths disagree on NDEBUG; called before a Simbody system is realized,
/// where the mismatch would otherwise crash (realizeTopology()).
void requireConsistentSimbody();

}  // namespace vrths
