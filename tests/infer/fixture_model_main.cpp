// Trains the generation suite's fixture model once per CTest run (FIXTURES_SETUP).
#include <ATen/Parallel.h>

#include <cstdio>

#include "tests/infer/fixture_model.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  at::set_num_threads(1);  // as the suite: the model repeats exactly
  sa::test::train_fixture_model(argv[1]);
  std::printf("fixture model trained in %s\n", argv[1]);
  return 0;
}
