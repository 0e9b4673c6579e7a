# Files (atomic writes, whole-file reads) without LibTorch: the launcher's `bvh info` uses them.
add_library(sa_files fs_util.cpp)
target_include_directories(sa_files PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(sa_files PUBLIC cxx_std_17)
target_link_libraries(sa_files PUBLIC fmt::fmt)

add_library(sa_core
  base64.cpp
  config_loader.cpp
  config_schema.cpp
  log.cpp
  progress.cpp
  runtime.cpp)
target_include_directories(sa_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(sa_core PUBLIC cxx_std_17)
target_link_libraries(sa_core
  PUBLIC sa_files fmt::fmt ${TORCH_LIBRARIES}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
set_source_files_properties(runtime.cpp PROPERTIES
  COMPILE_DEFINITIONS "SA_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
