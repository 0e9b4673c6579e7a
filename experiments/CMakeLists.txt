find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(sa_experiments
  html_report.cpp
  html_tables.cpp
  report.cpp
  run_summary.cpp
  runs_report.cpp
  sweep.cpp
  live_page.cpp
  viewer_assets.cpp
  viewer_motion.cpp)
target_link_libraries(sa_experiments PUBLIC sa_core sa_data sa_scene sa_eval nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(sa_experiments PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sa_experiments PRIVATE SA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
