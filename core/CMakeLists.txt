# rsim::core — the bottom layer: the error family and its diagnostics, the one unknown-choice
# message, did-you-mean and choice lists, confinement of untrusted folders, and NumPy's legacy
# generator (reference benchmarks' seeds). Depends on nothing.
add_library(rsim_core
  confined_folder.cc
  digest.cc
  error.cc
  numpy_random.cc
  strings.cc
)
# NumPy rounds uniform()'s product before its sum; so must rsim, on any -march.
set_source_files_properties(numpy_random.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_library(rsim::core ALIAS rsim_core)
rsim_target_defaults(rsim_core)
