#pragma once
// `vrths sweep --study FILE [--out DIR] [--workers N] [--isolate]`: many runs
// of one command (chirp or vbi) over a grid or a random sample of parameter
// values, in parallel on the local cores or across MPI ranks, gathered into
// one results table.
//
// Study file (INI):
//   [base]    any config keys, the same for every case (`controller = drc`)
//   [axes]    the keys to vary, each a comma list (`controller = outer,drc`)
//             or a range a:b[:step] (`run.speed_kmh = 200:400:10`; the step
//             defaults to 1, the range includes b when it lands on it);
//             a list-valued key separates its values by ';'
//             (`vehicle.masses = 514,4223.25; 600,4223.25`), and so may any key
//   [sweep]   mode = grid|random       grid: every combination, the first
//                                      axis varying slowest; random: `samples`
//                                      cases, each axis drawn independently
//             samples = N              random mode: number of cases
//             seed = S                 random mode: seed of the draws
//             command = vbi|chirp      the command each case runs (default vbi)
//             compare_standard = on|off  vbi: pass --compare-standard (off)
//   In random mode a list or a stepped range is drawn uniformly from its
//   values; a range a:b without a step is uniform on [a, b] (an integer key:
//   on the integers a..b).
//
// Every key and every value of every case is validated before anything is
// written (ConfigError naming it: exit 2). Case i runs in this process through
// the run API (apps/runs/Run.h): its Config is the built-in defaults, then
// --config FILE, then [base], then the case's axis values (the plug-ins of the
// command line are loaded already); its files go to DIR/cases/NNNN. A case
// that throws is recorded as bad-input (a ConfigError, exit_code 2) or error
// (any other exception, exit_code 1), one that trips an interlock as
// interlock (exit_code 3); either way the sweep goes on. With --isolate each
// case runs instead as a child process of the binary itself, `vrths COMMAND
// --key value ... --out DIR/cases/NNNN` (stdout and stderr in
// DIR/cases/NNNN/log.txt), so a plug-in that crashes (status crashed) cannot
// take the sweep down; both ways give the same results.csv (the timing
// columns aside).
//
// What is kept, key sweep.save (in [base], --config FILE or on the command
// line, which wins; it is not part of a case's parameters):
//   summary   DIR/results.csv, DIR/summary.md and DIR/study.ini only
//   metrics   (default) also each case's metrics.json, config.ini, case.ini
//             (its parameters), sweep.json (its exit code) and, for a case
//             that failed or warned, log.txt
//   all       also each case's timeseries.csv (and standard/timeseries.csv)
// Resume: a case whose directory holds a complete metrics.json (not of an
// interrupted run) for the same parameters (case.ini), and with `all` its
// timeseries.csv, is not run again: an interrupted sweep started again
// resumes. With `summary` nothing of a case is kept, so a sweep started again
// runs every case again.
//
// SIGINT/SIGTERM stop the running cases (the process-wide stop request of
// controllers/loop/Interrupt.h; with --isolate the children get SIGTERM);
// their directories are left without metrics.json, no table is written, the
// sweep prints how many cases finished and ends by the signal (exit status
// 128 + the signal number).
//
// Outputs: DIR/results.csv (one row per case, sorted by case id: case, the
// axis values, status, exit_code, then every numeric metric in a fixed,
// sorted column order; nested objects flattened as `standard.x`, short
// arrays as `name_1..name_K` plus `name_max`; the values are read back from
// each case's metrics.json text in both ways of running), DIR/summary.md
// (counts per status, the table of the main metrics, and for each numeric
// axis the min/median/max of the main metrics per axis value).
//
// Parallelism: --workers N cases at once (default: the CPUs the process may
// run on), on a pool of threads (with --isolate, N children). Under mpirun
// (OMPI_COMM_WORLD_SIZE > 1) rank 0 is the master: it hands case ids to the
// ranks >= 1 on request (a dynamic work queue; rank 0 sleeps between polls
// and runs no case), each of which keeps up to N cases running on its own
// pool and sends back each case's exit status and metrics text; rank 0
// writes the tables. Only a worker rank's main thread calls MPI. MPI is
// initialized only then, so neither `vrths sweep` without mpirun nor an
// isolated case's child process ever calls MPI. With one rank the sweep runs
// locally.

#include <map>
#include <string>
#include <vector>

#include "Cli.h"
#include "apps/runs/Batch.h"  // declareSweepParameters
#include "apps/runs/Study.h"  // Study, readStudy, flattenMetrics, formatValue

namespace vrths {

/// `vrths sweep`. Returns the exit status (0 when every case ran, whatever
/// its status; 2 bad study; 1 other errors).
int sweepCommand(const CommandLine& cl, int argc, char** argv);

}  // namespace vrths
