#pragma once
// A configuration's track profile and its spectrum (`vrths track`, later
// Python's vrths.track): the profile a vbi run with that configuration
// meets (trackProfileOf, apps/runs/Run.h) written as DIR/track_profile.csv,
// and its Welch PSD against the spectrum it was drawn from as
// DIR/track_psd.png and .svg (or only computed: trackReportOf). Nothing is
// printed.

#include <string>
#include <vector>

#include "apps/runs/Run.h"
#include "models/Config.h"

namespace vrths {

struct TrackReport {
    TrackProfileSample sample;  ///< the profile written
    double rms = 0;             ///< of the sample about its mean [m]
    double bandRms = 0;         ///< the spectrum's over its band [m]; 0 for a measured profile
    /// The sample's Welch PSD S(Omega) at wavenumbers Omega [rad/m] (up to
    /// twice the spectrum's band), and the spectrum's own (empty for a
    /// measured profile) [m^2/(rad/m)].
    std::vector<double> omega, psd, spectrumOmega, spectrum;
    std::vector<std::string> files;  ///< the paths written: the CSV, then the figure's PNG and SVG
};

/// The report of cfg's profile, nothing written (files empty). ConfigError
/// for bad keys and for irregularity = none (there is no profile).
TrackReport trackReportOf(const Config& cfg);

/// Writes the report of cfg's profile into dir (created), the figure
/// figureWidth x figureHeight [px] (0 x 0: its own size). ConfigError, before
/// anything is written, for bad keys, for irregularity = none (there is no
/// profile) and for a bad directory (key `out`).
TrackReport writeTrackReport(const Config& cfg, const std::string& dir, int figureWidth = 0,
                             int figureHeight = 0);

}  // namespace vrths
