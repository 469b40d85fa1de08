#include "experiments/cli/cli.hpp"

int main(int argc, char** argv) { return hhv::cli::run(argc, argv); }
