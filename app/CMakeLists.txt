# What the launcher needs, without LibTorch: argument parsing and `bvh info`.
add_library(sa_app_light cli_args.cpp bvh_info.cpp)
target_link_libraries(sa_app_light PUBLIC sa_motion_io PRIVATE nlohmann_json::nlohmann_json)

add_library(sa_app
  cli.cpp
  cmd_audio.cpp
  cmd_bvh.cpp
  cmd_config.cpp
  cmd_data.cpp
  cmd_direct.cpp
  cmd_eval.cpp
  cmd_export.cpp
  cmd_stream.cpp
  live_mic.cpp
  live_server.cpp
  stream_recorder.cpp
  cmd_sweep.cpp
  cmd_generate.cpp
  cmd_retarget.cpp
  cmd_train.cpp
  commands.cpp
  retarget_file.cpp
  run_setup.cpp)
target_link_libraries(sa_app PUBLIC sa_app_light sa_train sa_infer sa_agent sa_eval sa_experiments
  sa_retarget sa_export sa_smpl PRIVATE nlohmann_json::nlohmann_json yaml-cpp PkgConfig::HTTPLIB)

# socialagent-torch: every command; socialagent: the launcher users and tests run (app/launcher.cpp).
add_executable(socialagent-torch main.cpp)
target_link_libraries(socialagent-torch PRIVATE sa_app)
add_executable(socialagent launcher.cpp)
target_link_libraries(socialagent PRIVATE sa_app_light)
add_dependencies(socialagent socialagent-torch)
