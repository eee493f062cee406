# rsim::core — the bottom layer: the error family and its diagnostics, the one unknown-choice
# message, did-you-mean and choice lists, and confinement of untrusted folders. Depends on nothing.
add_library(rsim_core
  confined_folder.cc
  digest.cc
  error.cc
  strings.cc
)
add_library(rsim::core ALIAS rsim_core)
rsim_target_defaults(rsim_core)
