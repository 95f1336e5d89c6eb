#pragma once
// table.scale, resolved: the number a run multiplies Tab. 2's table by
// (docs/MODEL.md section 14.6). The key holds a positive number or `auto`
// (its default): 2 per wheel set on the platen for the car (8, 4, 2 for 1,
// 2, 4 tables: every table count gets the same loaded table), 1 for the
// quarter vehicle and the bare table (Tab. 2 itself).

#include "Config.h"

namespace vrths {

/// table.scale as a run uses it: the key's number, or what `auto` stands
/// for (above); ConfigError naming the key otherwise.
double tableScale(const Config& cfg);
/// Whether the key reads `auto`.
bool tableScaleIsAuto(const Config& cfg);

}  // namespace vrths
