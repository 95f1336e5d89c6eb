# apps/: the layers that assemble the libraries below into runs:
#   engines/  plant engines (Simbody, reference) over the sampled loop
#   runs/     the run API: a case from a Config -> a result in memory
#   identify/ system identification: excitation runs, recordings, Eq. 5 / Eq. 13 fits
#   reports/  what is made of runs and figures: the paper's study, the track report, tune's figure
#   cli/      the vrths binary: options -> run API -> files, exit status
#   python/   the Python module vrths over the run API (when pybind11 is found)
add_subdirectory(engines)
add_subdirectory(runs)
add_subdirectory(identify)
add_subdirectory(reports)
add_subdirectory(cli)
add_subdirectory(python)
