add_library(sa_app
  cli.cpp
  cmd_audio.cpp
  cli_args.cpp
  cmd_bvh.cpp
  cmd_config.cpp
  cmd_data.cpp
  cmd_direct.cpp
  cmd_eval.cpp
  cmd_sweep.cpp
  cmd_generate.cpp
  cmd_train.cpp
  commands.cpp
  run_setup.cpp)
target_link_libraries(sa_app PUBLIC sa_infer sa_agent sa_eval sa_experiments PRIVATE nlohmann_json::nlohmann_json)

add_executable(socialagent main.cpp)
target_link_libraries(socialagent PRIVATE sa_app)
