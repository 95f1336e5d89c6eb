#pragma once
// designReport(): the design numbers of a model-based controller as JSON,
// for a `vrths design` printout and for review: the ZOH model (Phi, Gamma),
// the requested s-plane and z-plane poles, K_f (Eq. 9), K_0 (Eq. 10), the
// achieved closed-loop poles, the steady-state Kalman gain and covariance,
// the estimator poles, and the compensator (Eq. 6) or observer filters as
// coefficients in z^-1. Building a report builds the controller, so bad
// parameters throw ConfigError exactly as a run would.

#include <string>

#include "Controller.h"
#include "models/Json.h"

namespace vrths {

JsonObject designReport(const std::string& controllerName, const ControllerContext& ctx);

}  // namespace vrths
