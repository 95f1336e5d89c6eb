#pragma once
// `none`: u[k] = x_r[k]. The reference goes straight into the table's own
// proportional loop (k_p of Eq. 13); no outer control, no compensation.
#include "Controller.h"

namespace vrths {

class NoneController : public Controller {
public:
    double update(double x_ref, const Measurement&) override { return x_ref; }
};

}  // namespace vrths
