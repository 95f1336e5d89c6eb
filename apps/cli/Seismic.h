#pragma once
// `vrths seismic`: the RTHS benchmark's seismic case (apps/runs/Seismic.h)
// with an ideal actuator; writes config.ini, timeseries.csv and metrics.json
// (its object "benchmark": J1..J9) in --out DIR and prints the criteria.

#include "Cli.h"

namespace vrths {

ExitStatus seismicCommand(const CommandLine& cl);

}  // namespace vrths
