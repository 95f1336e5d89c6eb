// Registration of the built-in controllers: one place, found by name.
#include "Controller.h"
#include "NoneController.h"

namespace vrths {

void registerBuiltinControllers(ControllerRegistry& registry) {
    registry.add({"none", "u = x_r: the table's own proportional loop only (no outer control)", {},
                  [](const ControllerContext&) { return std::make_unique<NoneController>(); }});
}

}  // namespace vrths
