find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)

# BVH in and out, Motion, rotations, mirroring, the named joints and the body's facing, without
# LibTorch (the launcher's `bvh info`, retarget, export and everything else through sa_data).
add_library(sa_motion_io
  motion/bvh_parser.cpp
  motion/bvh_writer.cpp
  motion/ground.cpp
  motion/foot_lock.cpp
  motion/joint_names.cpp
  motion/head_axis.cpp
  motion/joint_sets.cpp
  motion/mirror.cpp
  motion/motion.cpp
  motion/motion_ops.cpp
  motion/rotations.cpp)
target_link_libraries(sa_motion_io PUBLIC sa_files Eigen3::Eigen fmt::fmt)

# Retargeting onto other humanoid skeletons, without LibTorch.
add_library(sa_retarget
  retarget/humanoid.cpp
  retarget/retarget.cpp)
target_link_libraries(sa_retarget PUBLIC sa_motion_io PRIVATE fmt::fmt)

# SMPL-H and SMPL-X bodies and NumPy's .npz (libzip, Debian's libzip-dev), without LibTorch.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
add_library(sa_smpl smpl/npz.cpp smpl/smpl.cpp)
target_link_libraries(sa_smpl PUBLIC sa_motion_io PRIVATE PkgConfig::LIBZIP fmt::fmt)

# glTF 2.0 export with tinygltf (Debian's libtinygltf-dev), without LibTorch.
find_package(TinyGLTF CONFIG REQUIRED)
add_library(sa_export export/gltf_export.cpp)
target_link_libraries(sa_export PUBLIC sa_motion_io PRIVATE TinyGLTF::TinyGLTF
  nlohmann_json::nlohmann_json)

add_library(sa_data
  motion/feature_rig.cpp
  motion/features.cpp
  motion/fk_torch.cpp
  motion/motion_state.cpp
  audio/audio_features.cpp
  audio/audio_io.cpp
  audio/live_audio.cpp
  audio/mel_features.cpp
  audio/safetensors.cpp
  audio/turn_features.cpp
  audio/wavlm/attention.cpp
  audio/wavlm/encoder_layer.cpp
  audio/wavlm/feature_encoder.cpp
  audio/wavlm/feature_projection.cpp
  audio/wavlm/positional_embedding.cpp
  audio/wavlm/relative_position_bias.cpp
  audio/wavlm/wavlm_config.cpp
  audio/wavlm/wavlm_features.cpp
  audio/wavlm/wavlm_model.cpp
  dataset/adapters.cpp
  dataset/clip_store.cpp
  dataset/hdf5_file.cpp
  dataset/manifest.cpp
  dataset/motion_file.cpp
  dataset/preprocess.cpp
  dataset/synthetic.cpp
  dataset/synthetic_motion.cpp)
target_link_libraries(sa_data
  PUBLIC sa_motion_io sa_core Eigen3::Eigen
  PRIVATE sa_smpl yaml-cpp nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::SOXR Threads::Threads)
target_include_directories(sa_data PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(sa_data PUBLIC ${HDF5_C_LIBRARIES})
sa_use_torch_pch(sa_data)
