find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(sa_train
  checkpoint.cpp
  clip_dataset.cpp
  losses.cpp
  lr_schedule.cpp
  normalisation.cpp
  step_draws.cpp
  clip_energy.cpp
  distributed.cpp
  fused_adamw.cpp
  trainer.cpp
  training_curve.cpp)
target_link_libraries(sa_train
  PUBLIC sa_model
  PRIVATE sa_tensorboard opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
target_include_directories(sa_train PRIVATE ${OpenCV_INCLUDE_DIRS})
sa_use_torch_pch(sa_train)

# c10d's Gloo backend needs the gloo headers (Debian: libgloo-dev; official LibTorch: bundled).
include(CheckIncludeFileCXX)
set(CMAKE_REQUIRED_INCLUDES ${TORCH_INCLUDE_DIRS})
check_include_file_cxx(gloo/algorithm.h SA_FOUND_GLOO_HEADERS)
if(SA_FOUND_GLOO_HEADERS)
  set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS "SA_HAVE_GLOO;USE_C10D_GLOO")
  message(STATUS "socialagent: data-parallel training with c10d Gloo")
else()
  message(STATUS "socialagent: no gloo headers; training runs in one process only")
endif()

# The fused AdamW loop vectorises its square root only when sqrt need not set errno (its input is
# never negative). Without the shared precompiled header: clang refuses a PCH built with errno.
set_source_files_properties(fused_adamw.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno"
                            SKIP_PRECOMPILE_HEADERS ON)

# TensorBoard event files (protobuf: Debian's libprotobuf-dev and protobuf-compiler; Debian's
# LibTorch links the same libprotobuf).
find_package(Protobuf REQUIRED)
add_library(sa_tensorboard tensorboard/crc32c.cpp tensorboard/event_writer.cpp)
protobuf_generate(TARGET sa_tensorboard LANGUAGE cpp
                  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/tensorboard/event.proto
                  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/generated/train)
target_include_directories(sa_tensorboard
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${PROJECT_BINARY_DIR}/generated ${PROJECT_BINARY_DIR}/generated/train
          ${Protobuf_INCLUDE_DIRS})
target_link_libraries(sa_tensorboard PUBLIC sa_core PRIVATE protobuf::libprotobuf fmt::fmt)
