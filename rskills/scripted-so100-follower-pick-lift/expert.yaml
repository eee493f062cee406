# The parameters that identify this skill's policy. rsim hashes this file into each result's
# provenance: change the expert, bump the version here, and recorded baselines become stale.
policy: scripted_pick_lift
implementation: embodiments/so100_follower/pick_lift_expert.cc
version: 1
