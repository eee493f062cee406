#pragma once

// Scratch paths and workspaces for tests. ctest runs every test case as its own process, two at a
// time, so a fixed name under /tmp ("rsim_check_0") is shared by cases running at once: one
// case's file was checked by another (CheckTest.EachFaultExitsThreeNamingTheMismatch failed that
// way). Every name here carries the process id.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rsim::testing {

// temp_directory_path() / "<stem>_<pid>_<n>": unique to this process and call. Not created.
inline std::filesystem::path UniqueTempPath(const std::string& stem) {
  static int calls = 0;
  return std::filesystem::temp_directory_path() /
         (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
}

// A fresh rsim workspace at UniqueTempPath(stem): rskills/ (empty), eval/suites/ (with copies
// of the source tree's suites when `copy_suites`) and embodiments/, a link to the source tree's.
// The caller removes it (std::filesystem::remove_all) when done.
inline std::filesystem::path MakeTempWorkspace(const std::string& stem, bool copy_suites) {
  namespace fs = std::filesystem;
  const fs::path source = RSIM_SOURCE_DIR;
  const fs::path root = UniqueTempPath(stem);
  fs::create_directories(root / "eval" / "suites");
  fs::create_directories(root / "rskills");
  fs::create_directory_symlink(source / "embodiments", root / "embodiments");
  if (copy_suites) {
    for (const auto& e : fs::directory_iterator(source / "eval" / "suites")) {
      fs::copy_file(e.path(), root / "eval" / "suites" / e.path().filename());
    }
  }
  return root;
}

// Copies the in-tree skill `skill` into `root`/rskills/skill without its records and scores (its
// eval/ folder, its manifest's benchmarks), for a workspace whose suites are the test's own.
// Throws std::runtime_error when the manifest has no benchmarks block to drop.
inline void CopySkillWithoutRecords(const std::string& skill, const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  const fs::path copy = root / "rskills" / "skill";
  fs::copy(fs::path(RSIM_SOURCE_DIR) / "rskills" / skill, copy, fs::copy_options::recursive);
  fs::remove_all(copy / "eval");
  const fs::path manifest = copy / "rskill.yaml";
  std::stringstream text;
  text << std::ifstream(manifest).rdbuf();
  const std::string yaml = text.str();
  if (yaml.find("benchmarks:") == std::string::npos) {
    throw std::runtime_error(manifest.string() + " has no benchmarks block");
  }
  std::ofstream(manifest) << yaml.substr(0, yaml.find("benchmarks:")) << "benchmarks: {}\n";
}

}  // namespace rsim::testing
