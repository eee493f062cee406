# The parameters that identify this skill's policy. rsim hashes this file into each result's
# provenance: change an expert, bump the version here, and recorded baselines become stale.
policy: scripted (each Meta-World task's registered expert)
implementation: embodiments/sawyer/metaworld_expert.cc
version: 1
