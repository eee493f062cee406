#pragma once

// Where rsim finds its in-tree data (rskills/, scenes/, eval/suites/), and how a `--skill`
// argument names a skill.

#include <filesystem>
#include <string>
#include <vector>

namespace rsim::eval {

struct Workspace {
  std::filesystem::path root;

  std::filesystem::path skills_dir() const { return root / "rskills"; }
  std::filesystem::path scenes_dir() const { return root / "scenes"; }
  std::filesystem::path suites_dir() const { return root / "eval" / "suites"; }

  // $RSIM_ROOT if set, else the source tree rsim was built from.
  static Workspace Discover();

  // Resolves a skill name under rskills/, a skill folder, or a path to an rskill.yaml.
  // Throws rsim::InputError naming the known skills when nothing matches.
  std::filesystem::path ResolveSkill(const std::string& skill) const;

  // Skill folders under rskills/ that hold an rskill.yaml, sorted.
  std::vector<std::filesystem::path> SkillManifests() const;
  // scenes/<embodiment>/robot.yaml files, sorted.
  std::vector<std::filesystem::path> RobotFiles() const;
};

}  // namespace rsim::eval
