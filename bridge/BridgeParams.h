#pragma once
// Parameters of the numerical substructure: the bridge of K simply supported
// Euler-Bernoulli spans (docs/MODEL.md section 7) and the track irregularity
// (docs/MODEL.md section 10). Plain C++: nothing here includes Simbody.
//
// Keys, defaults and units: params() below and docs/PARAMETERS.md. The
// bridge is a (chosen) default of docs/MODEL.md section 7 because the paper
// gives only "198.2 m, 3 spans, linear FE". bridge.modes = 10: f_10 = 100 f_1
// = 202 Hz stays below the 1 kHz loop's Nyquist frequency, and truncation
// after 10 modes changes the static deflection under a point load by < 2e-4
// (terms fall as 1/n^4). bridge.integrator = zoh: the RTHS loop holds the
// measured F_I over each sample, and for a held force zoh is exact at any
// step (no period error, no stability limit) at the cost of the other two.
// irregularity.components = 1000: dOmega = 4.1e-3 rad/m over the default
// band, so the sample repeats only after 1.5 km, far longer than the bridge.
//
// Validation that needs more than one key or a bound other than > 0 / >= 0
// happens in fromConfig() / validate() and throws ConfigError naming key and
// value.

#include <string>
#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"

namespace vrths {

/// Declares the bridge.*, irregularity* and vehicle-bridge run (VbiParams)
/// keys into the registry. Idempotent.
void declareBridgeParameters();

/// Time integration of the modal equations over one sample (ModalBridge.h).
enum class BridgeIntegrator {
    Zoh,         ///< exact zero-order-hold discretization ("zoh")
    ChenRicles,  ///< Chen-Ricles explicit algorithm ("chen-ricles")
    Newmark      ///< Newmark average acceleration, gamma = 1/2, beta = 1/4 ("newmark")
};
/// "zoh", "chen-ricles", "newmark".
const char* integratorName(BridgeIntegrator integrator);

/// The bridge of K simply supported spans laid end to end, separated by
/// `gap`. Global position x is measured along the track from the left
/// support of the first span; span k occupies [spanStart(k), spanStart(k) + L_k].
struct BridgeParams {
    std::vector<double> spans{66.0, 66.0, 66.0};  // span lengths L_k [m]
    double gap = 0.1;                             // gap between spans [m]
    double flexuralRigidity = 1.1e12;             // EI [N*m^2]
    double massPerLength = 35000.0;               // m̄ [kg/m]
    double dampingRatio = 0.02;                   // zeta, all modes [-]
    int modesPerSpan = 10;                        // N [-]
    BridgeIntegrator integrator = BridgeIntegrator::Zoh;

    int numSpans() const { return int(spans.size()); }
    /// Global x of the left support of span k [m].
    double spanStart(int k) const;
    /// From the first span's left support to the last span's right support [m].
    double totalLength() const;

    /// Throws ConfigError naming the key and value of the first bad field:
    /// no span or a span <= 0, gap < 0, EI <= 0, m̄ <= 0, zeta < 0 or >= 1,
    /// modes < 1 (also non-finite values).
    void validate() const;
    /// Reads bridge.*; the keys must be declared (declareBridgeParameters()).
    static BridgeParams fromConfig(const Config& cfg);
    /// The bridge.* keys: declarations and reader (BridgeParams.cpp).
    static const ParamList<BridgeParams>& params();
};

}  // namespace vrths
