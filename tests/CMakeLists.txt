include(GoogleTest)
find_package(GTest REQUIRED)

# sa_add_test_suite(name SOURCES... LIBS...): one test executable per source folder.
function(sa_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SA_CLI_PATH="$<TARGET_FILE:socialagent>"
    SA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SA_SHARED_FIXTURES="${PROJECT_SOURCE_DIR}/../shared/fixtures")
  add_dependencies(${name} socialagent)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

sa_add_test_suite(test_core
  SOURCES core/config_loader_test.cpp core/fs_util_test.cpp core/progress_test.cpp
  LIBS sa_core)
sa_add_test_suite(test_app
  SOURCES app/cli_test.cpp app/cli_args_test.cpp
  LIBS sa_app)
sa_add_test_suite(test_data
  SOURCES data/rotations_test.cpp data/bvh_parser_test.cpp data/bvh_writer_test.cpp
          data/motion_test.cpp data/fk_torch_test.cpp data/audio_test.cpp
          data/manifest_test.cpp data/preprocess_test.cpp
          data/wavlm/wavlm_reference_test.cpp data/wavlm/relative_position_bias_test.cpp
          data/wavlm/wavlm_model_test.cpp data/synthetic_test.cpp
  LIBS sa_data sa_train nlohmann_json::nlohmann_json)
sa_use_torch_pch(test_data)

sa_add_test_suite(test_model
  SOURCES model/noise_schedule_test.cpp model/denoiser_test.cpp
  LIBS sa_model)
sa_use_torch_pch(test_model)

sa_add_test_suite(test_train
  SOURCES train/trainer_test.cpp
  LIBS sa_train nlohmann_json::nlohmann_json)
sa_use_torch_pch(test_train)

sa_add_test_suite(test_infer
  SOURCES infer/generation_test.cpp infer/guidance_test.cpp
  LIBS sa_infer)
sa_use_torch_pch(test_infer)

sa_add_test_suite(test_agent
  SOURCES agent/llm_client_test.cpp agent/mapping_test.cpp agent/signal_parser_test.cpp
          agent/director_test.cpp
  LIBS sa_agent)

sa_add_test_suite(test_eval
  SOURCES eval/metrics_test.cpp eval/evaluate_test.cpp eval/judge_test.cpp
  LIBS sa_eval)
sa_use_torch_pch(test_eval)

sa_add_test_suite(test_experiments
  SOURCES experiments/sweep_test.cpp
  LIBS sa_eval sa_experiments)
sa_use_torch_pch(test_experiments)
