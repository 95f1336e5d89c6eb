// Registration of the built-in controllers: one place, found by name.
#include "Controller.h"
#include "DobController.h"
#include "DrcController.h"
#include "NoneController.h"
#include "OuterLoop.h"
#include "PiLeadController.h"
#include "PreviewController.h"

namespace vrths {

void registerBuiltinControllers(ControllerRegistry& registry) {
    registry.add({"none",
                  "u = x_r: the table's own proportional loop only (no outer control)",
                  {},
                  [](const ControllerContext&) { return std::make_unique<NoneController>(); }});
    registry.add({"outer",
                  "outer loop alone: discrete pole placement (Eqs. 9-11) on a Kalman estimate of Eq. 5",
                  outerLoopParameterSpecs(),
                  [](const ControllerContext& ctx) { return std::make_unique<OuterController>(ctx); },
                  outerLoopTunables()});
    registry.add({"drc", "disturbance rejection control: outer loop + compensator d_e of F_L (Eqs. 6-8)",
                  drcParameterSpecs(),
                  [](const ControllerContext& ctx) { return std::make_unique<DrcController>(ctx); },
                  drcTunables()});
    registry.add({"dob", "baseline: outer loop + Iwasaki-style disturbance observer Q (P_n^-1 y - u)",
                  dobParameterSpecs(),
                  [](const ControllerContext& ctx) { return std::make_unique<DobController>(ctx); },
                  dobTunables()});
    registry.add(
        {"drc-preview",
         "drc + feedforward of the previewed known reference (the track ahead) through an inverse of "
         "the designed closed loop",
         drcPreviewParameterSpecs(),
         [](const ControllerContext& ctx) { return std::make_unique<DrcPreviewController>(ctx); },
         drcPreviewTunables()});
    registry.add(
        {"pi-lead",
         "the RTHS benchmark's sample controller: PI k_p + k_i/s on the error, phase lead on the target "
         "(Tustin)",
         piLeadParameterSpecs(),
         [](const ControllerContext& ctx) { return std::make_unique<PiLeadController>(ctx); },
         piLeadTunables()});
}

}  // namespace vrths
