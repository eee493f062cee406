// rsim with the throw-away test embodiments of tests/testdata/embodiments/ registered beside the
// shipped ones: the same CLI, the registry the same CMake folder scan generates
// (cmake/RsimEmbodiments.cmake) for those folders.

#include <iostream>
#include <string>
#include <vector>

#include "embodiments/registry.h"
#include "eval/cli.h"

namespace rsim::embodiments {
const Registry& WithTestEmbodiments();  // generated: test_table.cc
}  // namespace rsim::embodiments

int main(int argc, char** argv) {
  return rsim::eval::RunCli(std::vector<std::string>(argv, argv + argc),
                            rsim::embodiments::WithTestEmbodiments(), std::cout, std::cerr);
}
