#include <iostream>

#include "eval/cli.h"

int main(int argc, char** argv) {
  return rsim::eval::RunCli(std::vector<std::string>(argv, argv + argc), std::cout, std::cerr);
}
