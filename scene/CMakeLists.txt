# What the director and the generator both speak, without LibTorch: the signals file, world
# placement (top view, the partner's place), the round view the director sees, the transcript, the generated conversation's folder.
add_library(sa_scene
  conversation.cpp
  signals.cpp
  transcript.cpp
  world.cpp)
target_link_libraries(sa_scene PUBLIC sa_motion_io sa_files nlohmann_json::nlohmann_json
  Eigen3::Eigen fmt::fmt)
