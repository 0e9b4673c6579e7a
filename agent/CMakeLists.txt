find_package(CURL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(sa_agent
  context.cpp
  director.cpp
  http.cpp
  json_schema.cpp
  judge.cpp
  llm_client.cpp
  live_director.cpp
  llm_director.cpp
  mapping.cpp
  pose_image.cpp
  prompts.cpp
  rules_director.cpp
  signal_parser.cpp
  transcript.cpp)
target_link_libraries(sa_agent PUBLIC sa_scene sa_data nlohmann_json::nlohmann_json
  PRIVATE CURL::libcurl opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(sa_agent PRIVATE ${OpenCV_INCLUDE_DIRS})
set_source_files_properties(prompts.cpp PROPERTIES
  COMPILE_DEFINITIONS "SA_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
