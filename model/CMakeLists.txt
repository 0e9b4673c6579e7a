add_library(sa_model
  adaln_block.cpp
  checkpoint.cpp
  condition_encoder.cpp
  denoiser.cpp
  cpu_kernels.cpp
  noise_schedule.cpp
  prediction.cpp)
target_link_libraries(sa_model PUBLIC sa_data)
sa_use_torch_pch(sa_model)
