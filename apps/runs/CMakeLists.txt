# vrths_runs: the run API. A case (chirp, vbi with any controller or the
# standard models) built from a Config, run in memory, its result returned
# (time series, metrics, stop record), with optional streaming writers of a
# run directory; the robustness study, the sweep, the tuner and the
# identification test (`vrths excite`, Excitation.h) stand on it, and the
# benchmark's measurements (`vrths bench`, Bench.h). No
# Boost.Program_options, no printing.
add_library(vrths_runs STATIC Run.cpp ExitStatus.cpp Robustness.cpp Batch.cpp Tune.cpp Pareto.cpp Excitation.cpp Study.cpp LinkRuns.cpp
            Sweep.cpp AllParameters.cpp Bench.cpp MatFile.cpp Modes.cpp TableMetrics.cpp Seismic.cpp)
find_package(Threads REQUIRED)
target_link_libraries(vrths_runs PRIVATE NLopt::nlopt)
# libmatio (Debian libmatio-dev): the MAT-files of `output.mat = on` (MatFile.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # GLOBAL: the tests read the files back
target_link_libraries(vrths_runs PRIVATE PkgConfig::MATIO)
target_link_libraries(vrths_runs PUBLIC Threads::Threads vrths_link vrths_engines vrths_loop vrths_controllers vrths_bridge vrths_models)
target_compile_options(vrths_runs PRIVATE ${VRTHS_WARNINGS})
