#pragma once
// What a controller setting costs, on the identified table model: the loop
// broken at the table's command input, its stability margins and the
// command that sensor noise alone causes (docs/MODEL.md section 15).
//
// The loop. The controller's output u[k] [m] is the command held (ZOH) into
// the table's own analog proportional loop, the input of Eq. 5. Breaking
// the loop there, the plant is driven by an injected u_in[k] while the
// controller, with x_r = 0, sees the plant's readings y[k] and computes
// u_c[k] (an observer inside it believes u_c was applied, as at any loop
// break at the plant input). With the plant in sinusoidal steady state
// u_in[k] = cos(w k T),
//   L(e^{iwT}) = -U_c(w) / U_in(w)
// so that the closed loop is 1 / (1 + L) (S, the input sensitivity). The
// controller is treated as a black box: L is measured by running a fresh
// controller over an integer number of periods (after its own transient)
// and taking one DFT bin, exact for a linear time-invariant law; every
// controller of the registry (and a plug-in's) is analysed the same way.
//
// The margins, from L on a logarithmic grid refined by bisection at each
// crossing: gain crossover |L| = 1 -> phase margin 180 deg + arg L (the
// smallest over crossings) and delay margin PM / w_c [s] (the smallest);
// phase crossover arg L = -180 deg (mod 360) -> gain margin -20 log10 |L|
// [dB] (the smallest); the sensitivity peak max |1 / (1 + L)| [dB] over the
// grid. A loop with no gain crossover (|L| < 1 everywhere, e.g. `none`)
// has infinite phase and delay margins; none with a phase crossover,
// infinite gain margin.
//
// The command's noise. With independent white sensor noise of RMS sigma_i
// on the readings (LVDT, accelerometer, load cell), the closed loop's
// command has variance sum_i sigma_i^2 sum_k h_i[k]^2, h_i the closed-loop
// response of u to a unit impulse on reading i: the linear noise-to-command
// gain of the designed loop, the RMS of u caused by the noise alone. With
// sensors.noise_streams = shared the LVDT's and the load cell's noise are
// one draw: their term is the response to sigma_x on x and sigma_F on F
// at once, in place of the two apart.
//
// Timing: a few 10^5 controller updates per analysis (tens of ms); no state
// kept between calls.

#include <Eigen/Dense>
#include <functional>
#include <memory>

#include "Controller.h"
#include "LinearModel.h"
#include "models/Parameters.h"

namespace vrths {

/// A sampled linear plant of the table: x[k+1] = Phi x[k] + Gamma u[k],
/// readings x_table = Cx x, a_table = Ca x, F_actuator = platenMass * a_table
/// (a bare table: the load cell measures the platen's inertia).
struct SampledTablePlant {
    Eigen::MatrixXd Phi;
    Eigen::VectorXd Gamma;
    Eigen::RowVectorXd Cx, Ca;
    double platenMass = 0;  ///< [kg]
    double Ts = 1e-3;       ///< sample period [s]

    /// The ZOH model of Eq. 5 at Ts (LinearTableModel::discretizeZoh).
    static SampledTablePlant ofEq5(const LinearModelParams& model, double Ts);
};

/// The stability margins of a loop broken at the command input.
struct LoopMargins {
    double gainDb = 0;             ///< gain margin [dB]; +inf without phase crossover
    double phaseDeg = 0;           ///< phase margin [deg]; +inf without gain crossover
    double delayMs = 0;            ///< delay margin PM / w_c [ms]; +inf without gain crossover
    double sensitivityPeakDb = 0;  ///< max |1 / (1 + L)| [dB]
    double gainCrossoverHz = 0;    ///< where the phase margin is taken [Hz]; 0 if none
    double phaseCrossoverHz = 0;   ///< where the gain margin is taken [Hz]; 0 if none
};

/// Makes a fresh controller of the design under analysis.
using ControllerMaker = std::function<std::unique_ptr<Controller>()>;

/// L(e^{iwT}) at f [Hz] (0 < f < 1 / (2 Ts)); see the header comment.
std::complex<double> loopGainAt(const ControllerMaker& make, const SampledTablePlant& plant, double f);

/// The margins over frequencies [fLow, 0.98 f_Nyquist] [Hz] (points per decade).
LoopMargins loopMargins(const ControllerMaker& make, const SampledTablePlant& plant, double fLow = 0.2,
                        int pointsPerDecade = 40);

/// RMS [m] of the closed loop's command caused by the sensors' noise alone
/// (the linear figure of the header comment; 0 when sensors.noise is off).
/// +inf when the closed loop does not settle (unstable).
double commandNoiseRms(const ControllerMaker& make, const SampledTablePlant& plant,
                       const SensorParams& sensors);

}  // namespace vrths
