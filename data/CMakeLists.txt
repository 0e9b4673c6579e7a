find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)

add_library(sa_data
  adapters.cpp
  audio_features.cpp
  audio_io.cpp
  bvh_parser.cpp
  bvh_writer.cpp
  clip_store.cpp
  feature_rig.cpp
  features.cpp
  fk_torch.cpp
  joint_sets.cpp
  hdf5_file.cpp
  manifest.cpp
  mel_features.cpp
  mirror.cpp
  motion.cpp
  motion_ops.cpp
  motion_state.cpp
  preprocess.cpp
  rotations.cpp
  safetensors.cpp
  synthetic.cpp
  wavlm/attention.cpp
  wavlm/encoder_layer.cpp
  wavlm/feature_encoder.cpp
  wavlm/feature_projection.cpp
  wavlm/positional_embedding.cpp
  wavlm/relative_position_bias.cpp
  wavlm/wavlm_config.cpp
  wavlm/wavlm_features.cpp
  wavlm/wavlm_model.cpp)
target_link_libraries(sa_data
  PUBLIC sa_core Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::SOXR)
target_include_directories(sa_data PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(sa_data PUBLIC ${HDF5_C_LIBRARIES})
sa_use_torch_pch(sa_data)
