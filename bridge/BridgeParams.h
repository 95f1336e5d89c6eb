#pragma once
// Parameters of the numerical substructure: the bridge of K simply supported
// Euler-Bernoulli spans (docs/MODEL.md section 7) and the track irregularity
// (docs/MODEL.md section 10). Plain C++: nothing here includes Simbody.
//
// Keys and defaults (SI units; the bridge is a (chosen) default of docs/MODEL.md
// section 7 because the paper gives only "198.2 m, 3 spans, linear FE"):
//
//   bridge.spans            66,66,66   span lengths L_k [m], comma-separated
//   bridge.gap              0.1        gap between consecutive spans [m]
//                                      (3 x 66 + 2 x 0.1 = 198.2 m in all)
//   bridge.EI               1.1e12     flexural rigidity EI [N*m^2]
//   bridge.mass_per_length  35000      girder mass per length m̄ [kg/m]
//                                      (EI, m̄ give f1 = 2.02 Hz for 66 m)
//   bridge.damping_ratio    0.02       modal damping ratio zeta, every mode [-]
//   bridge.modes            10         modes per span [-]: f_10 = 100 f_1
//                                      = 202 Hz stays well below the Nyquist
//                                      frequency of the 1 kHz control rate,
//                                      and truncation after 10 modes changes
//                                      the static deflection under a point
//                                      load by < 2e-4 (terms fall as 1/n^4)
//   bridge.integrator       zoh        zoh | chen-ricles | newmark: exact
//                                      zero-order-hold discretization is the
//                                      default because the RTHS loop holds
//                                      the measured F_I over each sample, and
//                                      for a held force zoh is exact at any
//                                      step (no period error, no stability
//                                      limit) at the same cost per step as
//                                      the other two
//   irregularity            none       none | german-low | german-high
//                                      (the paper's runs have no irregularity)
//   irregularity.min_wavelength 1.5    shortest wavelength of the sample [m]
//   irregularity.max_wavelength 120    longest wavelength of the sample [m]
//                                      (1.5-120 m: the common band, docs/MODEL.md
//                                      section 10)
//   irregularity.components 1000       number of cosines in the sample [-]
//                                      (dOmega = 4.1e-3 rad/m over the default
//                                      band: the sample repeats only after
//                                      2 pi / dOmega = 1.5 km, far longer than
//                                      the 198.2 m bridge)
//   run.seed (existing)                seeds the irregularity phases
//
// bridgeParameterSpecs() returns the declarations of all these keys except
// run.seed; declareBridgeParameters() declares them into the registry
// (idempotent: re-declaring an identical spec is a no-op). Validation that
// needs more than one key or a bound other than > 0 / >= 0 happens in
// fromConfig() / validate() and throws ConfigError naming key and value.

#include <string>
#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"

namespace vrths {

/// Declarations of the bridge.* and irregularity* keys (see the table above).
std::vector<ParamSpec> bridgeParameterSpecs();
/// Declares bridgeParameterSpecs() into the registry. Idempotent.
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
