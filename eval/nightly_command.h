#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct NightlyOptions {
  std::string out;  // results/nightly/<date>
  int jobs = 2;
  bool videos = true;  // film up to two failed episodes of each suite (else its first)
  std::string renderer = "auto";
  std::string command_line;
  std::vector<std::string> skills;  // --skill: only these (default: every skill under rskills/)
  // --policy: a candidate in place of each skill's own (a registered one, or ws://HOST:PORT);
  // one server serves one policy, so it needs --skill.
  std::string policy;
  std::string policy_mapping;  // a served policy's observation mapping (--policy-mapping)
  // --slurm: submit tonight to Slurm instead of running it here (see SubmitNightly below).
  bool slurm = false;
  int shards = 4;          // array tasks per suite (fewer when a suite has fewer episodes)
  std::string partition;   // empty: the cluster's default
  std::string time_limit;  // per shard task; empty: the partition's
  bool dry_run = false;    // print the batch scripts, submit nothing
  // --from-merged: tonight's results are OUT/<skill>/<suite>/merged.json (the Slurm report job).
  bool from_merged = false;
};

// Runs every runnable skill's suites (a skill whose own policy rsim can run), judges each against
// its recorded baseline with rsim gate --dynamic's verdict (eval/gate.h), and writes
// summary.json, summary.md and index.html (eval/nightly_page.h). Progress goes to `err`:
// "nightly [i/N] skill / suite", then each episode as `rsim eval` shows it (a bar on a
// terminal, a line per episode otherwise). Returns 0, or 1 if a verdict is not a pass.
//
// With --slurm it runs nothing here: each (skill, suite) becomes a job array and its merge job
// (rsim submit slurm) into OUT/<skill>/<suite>/, and one report job after every merge job
// (afterany) runs `rsim nightly --from-merged`, which judges and pages the merged results as
// above; a suite whose shards did not merge, or that could not be submitted, is tonight's "could
// not run" entry. Throws rsim::InputError (bad flags, an OUT that holds an earlier Slurm
// nightly), rsim::Error (sbatch missing or refusing).
int NightlyCommand(const Workspace& ws, const NightlyOptions& options, std::ostream& out,
                   std::ostream& err);

// `rsim nightly`'s flags (eval/cli.cc registers the command).
void AddNightlyFlags(CLI::App& command, NightlyOptions& options);

}  // namespace rsim::eval
