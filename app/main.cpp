#include "app/cli.h"

int main(int argc, char** argv) { return sa::app::run_cli(argc, argv); }
