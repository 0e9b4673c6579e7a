add_library(sa_infer
  dyad_generator.cpp
  live.cpp
  pacer.cpp
  round_constraints.cpp
  root_decode.cpp
  guidance.cpp
  projection.cpp
  postprocess.cpp
  sampler.cpp
  video.cpp)
target_link_libraries(sa_infer PUBLIC sa_model sa_scene nlohmann_json::nlohmann_json)
sa_use_torch_pch(sa_infer)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_link_libraries(sa_infer PRIVATE opencv_core opencv_imgproc)
target_include_directories(sa_infer PRIVATE ${OpenCV_INCLUDE_DIRS})
