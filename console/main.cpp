// tiltops: the one executable. A thin main over the libraries (console/cli.cpp).
#include "console/cli.hpp"

int main(int argc, char** argv) { return tiltops::console::RunCli(argc, argv); }
