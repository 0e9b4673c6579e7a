add_library(sa_core
  base64.cpp
  config_loader.cpp
  config_schema.cpp
  fs_util.cpp
  log.cpp
  progress.cpp
  runtime.cpp)
target_include_directories(sa_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(sa_core PUBLIC cxx_std_17)
target_link_libraries(sa_core
  PUBLIC fmt::fmt ${TORCH_LIBRARIES}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
set_source_files_properties(runtime.cpp PROPERTIES
  COMPILE_DEFINITIONS "SA_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
