// The torch headers every torch-using target precompiles once (see CMakeLists.txt).
#pragma once
#include <torch/torch.h>
