// `socialagent bvh info FILE`: a BVH file's structure as JSON. Free of LibTorch, so the launcher
// (app/launcher.cpp) answers it without loading the model libraries.
#pragma once

#include "app/commands.h"

namespace sa::app {

int bvh_info(const Words& words);

}  // namespace sa::app
