add_library(sa_data
  bvh_parser.cpp
  bvh_writer.cpp
  features.cpp
  fk_torch.cpp
  mirror.cpp
  motion.cpp
  motion_ops.cpp
  motion_state.cpp
  rotations.cpp)
target_link_libraries(sa_data PUBLIC sa_core Eigen3::Eigen)
sa_use_torch_pch(sa_data)
