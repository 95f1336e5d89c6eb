# vrths_reports: what is made of runs and figures together: the paper's
# study (its runs, figures and report.md, `vrths study`), a track profile and
# its PSD figure (`vrths track`), a tuning's convergence figure (`vrths
# tune`), the real-time latency histogram (`vrths bench`). Above the run API and render/, so that the CLI and Python call the
# same code. No Boost.Program_options, no printing.
add_library(vrths_reports STATIC PaperStudy.cpp TrackReport.cpp TuneFigure.cpp BenchFigure.cpp CarStudy.cpp)
target_link_libraries(vrths_reports PUBLIC vrths_runs vrths_render)
target_compile_options(vrths_reports PRIVATE ${VRTHS_WARNINGS})
