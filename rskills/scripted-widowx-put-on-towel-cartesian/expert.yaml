# The parameters that identify this skill's policy. rsim hashes this file into each result's
# provenance: change the expert, bump the version here, and recorded baselines become stale.
policy: scripted_put_on_towel
implementation: embodiments/widowx/put_on_towel_expert.cc
version: 1
