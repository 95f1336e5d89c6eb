#include "TrackReport.h"

#include <cmath>

#include "bridge/TrackIrregularity.h"
#include "models/TimeSeries.h"
#include "render/Figures.h"
#include "render/FrequencyResponse.h"

namespace vrths {

TrackReport trackReportOf(const Config& cfg) {
    if (cfg.getString("irregularity") == "none")
        throw ConfigError("irregularity", "none",
                          "vrths track needs a profile: german-low|german-high|fra-1..fra-6|file");
    TrackReport report;
    report.sample = trackProfileOf(cfg);  // ConfigError before anything is written
    const TrackProfileSample& sample = report.sample;
    const TrackIrregularityParams params = TrackIrregularityParams::fromConfig(cfg);
    // Welch: segments of the largest power of two up to a quarter of the profile.
    WelchOptions welch;
    welch.segment = 16;
    while (size_t(welch.segment) * 8 <= sample.z.size()) welch.segment *= 2;
    const PowerSpectrum g = estimatePsd(sample.z, sample.spacing, welch);
    std::vector<double>&omega = report.omega,
    &psd = report.psd;  // S(Omega) = G(f) / (2 pi) at Omega = 2 pi f
    const double omegaTop = isSpectrum(params.kind) ? 2.0 * (2 * M_PI / params.minWavelength) : 1e300;
    for (size_t k = 0; k < g.frequency.size() && 2 * M_PI * g.frequency[k] <= omegaTop; ++k) {
        omega.push_back(2 * M_PI * g.frequency[k]);
        psd.push_back(g.psd[k] / (2 * M_PI));
    }
    std::vector<double>&specOmega = report.spectrumOmega, &spec = report.spectrum;
    if (isSpectrum(params.kind)) {
        const TrackIrregularity z(params);
        for (double f : logFrequencies(z.minWavenumber(), z.maxWavenumber(), 200)) {
            specOmega.push_back(f);
            spec.push_back(z.spectrum().psd(f));
        }
        report.bandRms = std::sqrt(z.bandVariance());
    }
    double mean = 0, var = 0;
    for (double v : sample.z) mean += v / double(sample.z.size());
    for (double v : sample.z) var += (v - mean) * (v - mean) / double(sample.z.size());
    report.rms = std::sqrt(var);
    return report;
}

TrackReport writeTrackReport(const Config& cfg, const std::string& dir, int figureWidth, int figureHeight) {
    TrackReport report = trackReportOf(cfg);  // ConfigError before anything is written
    prepareOutputDir(dir);
    report.files.push_back(dir + "/track_profile.csv");
    writeFileAtomically(report.files.back(), trackProfileCsv(report.sample));
    Figure f = trackPsdFigure("Track profile " + report.sample.kind + ": PSD of the sample and the spectrum",
                              report.omega, report.psd, report.spectrumOmega, report.spectrum);
    resizeFigure(f, figureWidth, figureHeight);
    for (const auto& p : writeFigureFiles(f, dir + "/track_psd")) report.files.push_back(p);
    return report;
}

}  // namespace vrths
