# The parameters that identify this skill's policy. rsim hashes this file into each result's
# provenance: change the expert, bump the version here, and recorded baselines become stale.
policy: scripted_pick_can
implementation: embodiments/google_robot/pick_can_expert.cc
version: 1
