cmake_minimum_required(VERSION 3.18)
project(socialagent VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SA_BUILD_BENCH "Build the benchmarks" ON)
option(SA_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies SA_SANITIZE)" OFF)
# SA_SANITIZE=address,undefined: every target built and linked with those sanitizers
# (scripts/test.sh --sanitize builds this with clang into build-sanitize/).
set(SA_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
if(SA_FUZZ AND NOT SA_SANITIZE)
  set(SA_SANITIZE "address,undefined")
endif()
if(SA_SANITIZE)
  # The Sanitize build type (scripts/test.sh --sanitize): fast enough to run the suites, with
  # line numbers in the reports and assertions on.
  set(CMAKE_C_FLAGS_SANITIZE "-O1 -gline-tables-only")
  set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -gline-tables-only")
  add_compile_options(-fsanitize=${SA_SANITIZE} -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SA_SANITIZE})
endif()
if(SA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# LibTorch: Debian's libtorch-dev is found as is; an official (CUDA) LibTorch through -DTorch_DIR=...
find_package(Torch REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
# The live page's HTTP server (app/live_server.cpp): Debian's libcpp-httplib-dev, a compiled
# library with a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# One precompiled torch header shared by every target that includes torch (saves ~15 s a file).
add_library(sa_torch_pch OBJECT cmake/pch_anchor.cpp)
target_link_libraries(sa_torch_pch PUBLIC ${TORCH_LIBRARIES})
target_compile_features(sa_torch_pch PUBLIC cxx_std_17)
target_precompile_headers(sa_torch_pch PUBLIC cmake/torch_pch.h)

# sa_use_torch_pch(target): give a target the shared torch precompiled header.
function(sa_use_torch_pch target)
  target_precompile_headers(${target} REUSE_FROM sa_torch_pch)
endfunction()

# The pipeline, each folder one library; a folder links only to those before it.
add_subdirectory(core)
add_subdirectory(data)
add_subdirectory(scene)
add_subdirectory(model)
add_subdirectory(train)
add_subdirectory(infer)
add_subdirectory(agent)
add_subdirectory(eval)
add_subdirectory(experiments)
add_subdirectory(app)

if(SA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
