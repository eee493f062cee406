# The parameters that identify this skill's policy. rsim hashes this file into each result's
# provenance: change the expert, bump the version here, and recorded baselines become stale.
policy: scripted_push_to_target
implementation: embodiments/ur5e/push_to_target_expert.cc
version: 1
