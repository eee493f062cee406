#pragma once

// The compatibility matrix: every in-tree skill x every rsim embodiment, checked against a
// hand-written expectation (tests/testdata/compatibility_matrix.yaml).

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "eval/workspace.h"

namespace rsim::eval {

struct MatrixCell {
  std::string skill, embodiment;
  bool compatible = false;
  std::vector<std::string> failed;  // subjects of the failing checks
  bool expected_compatible = false;
  std::vector<std::string> expected;  // reasons that must be among `failed`
  bool matches = false;
  std::string why;  // when it does not match
};

// Checks every pair. Throws rsim::InputError if the expectation file is malformed or misses a
// skill.
std::vector<MatrixCell> CheckMatrix(const Workspace& ws, const std::filesystem::path& expected);

// `rsim check --all`: prints the matrix; 0 when every verdict matches, 1 otherwise.
int CheckAllCommand(const Workspace& ws, const std::filesystem::path& expected, std::ostream& out);

}  // namespace rsim::eval
