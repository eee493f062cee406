# The parameters that identify this skill's policy. rsim hashes this file into each result's
# provenance: change the expert, bump the version here, and recorded baselines become stale.
policy: scripted_pick_place
implementation: embodiments/franka_panda/pick_place_expert.cc
version: 1
