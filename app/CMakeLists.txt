add_library(sa_app
  cli.cpp
  cli_args.cpp
  cmd_config.cpp
  commands.cpp
  run_setup.cpp)
target_link_libraries(sa_app PUBLIC sa_data)

add_executable(socialagent main.cpp)
target_link_libraries(socialagent PRIVATE sa_app)
