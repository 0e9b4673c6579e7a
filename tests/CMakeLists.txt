include(GoogleTest)
find_package(GTest REQUIRED)

# sa_test_target(name): what every test program sees (tests/test_utils.h).
function(sa_test_target name)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SA_CLI_PATH="$<TARGET_FILE:socialagent>"
    SA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SA_SHARED_FIXTURES="${PROJECT_SOURCE_DIR}/../shared/fixtures")
  add_dependencies(${name} socialagent)
endfunction()

# sa_add_test_suite(name SOURCES... LIBS... [PROPERTIES...]): one test executable per source
# folder; PROPERTIES go to every test it holds.
function(sa_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  sa_test_target(${name})
  # ctest -j2 runs two LibTorch processes on the cores: OpenMP threads that spin while they wait
  # made a neighbour 27x slower (docs/performance.md "Threads"); passive waiting shares the cores, and one
  # thread per test keeps each process to its share. (Two properties: a list value does not
  # survive gtest_discover_tests.) A test that needs threads sets them itself.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 LABELS ${name} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                                  ENVIRONMENT_MODIFICATION OMP_NUM_THREADS=set:1
                                  ${ARG_PROPERTIES})
endfunction()

sa_add_test_suite(test_core
  SOURCES core/base64_test.cpp core/config_loader_test.cpp core/fs_util_test.cpp
          core/progress_test.cpp core/runtime_test.cpp
  LIBS sa_core)
sa_add_test_suite(test_app
  SOURCES app/cli_test.cpp app/cli_args_test.cpp app/hostile_input_test.cpp
          app/generate_split_test.cpp app/live_server_test.cpp app/live_mic_test.cpp
  LIBS sa_app PkgConfig::HTTPLIB)
sa_add_test_suite(test_data
  SOURCES data/motion/rotations_test.cpp data/motion/bvh_parser_test.cpp
          data/motion/bvh_writer_test.cpp data/motion/motion_test.cpp data/motion/fk_torch_test.cpp
          data/motion/feature_rig_test.cpp data/motion/ground_test.cpp
          data/motion/foot_lock_test.cpp
          data/audio/audio_test.cpp data/audio/turn_features_test.cpp
          data/audio/wavlm/wavlm_reference_test.cpp
          data/audio/wavlm/relative_position_bias_test.cpp data/audio/wavlm/wavlm_model_test.cpp
          data/dataset/manifest_test.cpp data/dataset/preprocess_test.cpp
          data/dataset/synthetic_test.cpp
  LIBS sa_data sa_train nlohmann_json::nlohmann_json)
sa_use_torch_pch(test_data)

# Your own character: retargeting and glTF export (no LibTorch).
sa_add_test_suite(test_character
  SOURCES data/retarget/retarget_test.cpp data/export/gltf_export_test.cpp
          data/smpl/smpl_test.cpp
  LIBS sa_retarget sa_export sa_smpl nlohmann_json::nlohmann_json)

# What the director, the generator and the metrics share (no LibTorch): the conversation's folder.
sa_add_test_suite(test_scene
  SOURCES scene/conversation_test.cpp
  LIBS sa_scene)

sa_add_test_suite(test_model
  SOURCES model/noise_schedule_test.cpp model/denoiser_test.cpp model/prediction_test.cpp
          model/cpu_kernels_test.cpp
  LIBS sa_model)
sa_use_torch_pch(test_model)

sa_add_test_suite(test_train
  SOURCES train/trainer_test.cpp train/losses_test.cpp train/fused_adamw_test.cpp
          train/tensorboard_test.cpp
  LIBS sa_train sa_tensorboard nlohmann_json::nlohmann_json)
sa_use_torch_pch(test_train)

# The generation suite's model trains once per ctest run (tests/infer/fixture_model.h).
set(SA_FIXTURE_MODEL_DIR "${CMAKE_CURRENT_BINARY_DIR}/fixture_model")
add_executable(make_fixture_model infer/fixture_model_main.cpp)
target_link_libraries(make_fixture_model PRIVATE sa_train sa_infer)
sa_test_target(make_fixture_model)
sa_use_torch_pch(make_fixture_model)
add_test(NAME fixture.generation_model
         COMMAND make_fixture_model "${SA_FIXTURE_MODEL_DIR}")
set_tests_properties(fixture.generation_model PROPERTIES
  FIXTURES_SETUP generation_model TIMEOUT 900
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
sa_add_test_suite(test_infer
  SOURCES infer/generation_test.cpp infer/guidance_test.cpp infer/energy_test.cpp
          infer/self_condition_test.cpp infer/prefix_condition_test.cpp infer/partner_motion_test.cpp
          infer/root_decode_test.cpp infer/projection_test.cpp infer/round_constraints_test.cpp infer/sampler_test.cpp
  LIBS sa_train sa_infer PkgConfig::HTTPLIB
  PROPERTIES FIXTURES_REQUIRED generation_model)
target_compile_definitions(test_infer PRIVATE SA_FIXTURE_MODEL_DIR="${SA_FIXTURE_MODEL_DIR}")
sa_use_torch_pch(test_infer)
# Generation's parts that need no model: the stream's pacing (no clock), the resolved config.
sa_add_test_suite(test_infer_parts
  SOURCES infer/pacer_test.cpp infer/generation_config_test.cpp
  LIBS sa_infer)
# Live streaming at real-time pace measures its own latency: alone on the cores (a neighbour
# test made its rounds fall behind, 1.52 s where it answers in 0.77 s alone).
sa_add_test_suite(test_stream
  SOURCES infer/stream_test.cpp
  LIBS sa_train sa_infer PkgConfig::HTTPLIB
  PROPERTIES FIXTURES_REQUIRED generation_model RUN_SERIAL TRUE)
target_compile_definitions(test_stream PRIVATE SA_FIXTURE_MODEL_DIR="${SA_FIXTURE_MODEL_DIR}")
sa_use_torch_pch(test_stream)

sa_add_test_suite(test_agent
  SOURCES agent/llm_client_test.cpp agent/mapping_test.cpp agent/signal_parser_test.cpp
          agent/director_test.cpp agent/judge_test.cpp
  LIBS sa_agent PkgConfig::HTTPLIB)

sa_add_test_suite(test_eval
  SOURCES eval/metrics_test.cpp eval/evaluate_test.cpp eval/smpl_pipeline_test.cpp
          eval/breakdown_test.cpp eval/interaction_test.cpp eval/gesture_peaks_test.cpp
  LIBS sa_eval)
sa_use_torch_pch(test_eval)

sa_add_test_suite(test_experiments
  SOURCES experiments/sweep_test.cpp experiments/viewer_motion_test.cpp
          experiments/runs_report_test.cpp
  LIBS sa_train sa_eval sa_experiments)
sa_use_torch_pch(test_experiments)

# The layering (README "Map of the folders"): no folder includes one above it.
add_test(NAME layering.check_layers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering.check_layers PROPERTIES TIMEOUT 60 LABELS layering)
# No function over 80 lines (STYLE rule 12).
add_test(NAME layering.check_functions
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_functions_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering.check_functions PROPERTIES TIMEOUT 60 LABELS layering)
