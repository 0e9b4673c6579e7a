find_package(benchmark REQUIRED)

add_executable(data_bench data_bench.cpp)
target_link_libraries(data_bench PRIVATE sa_data benchmark::benchmark)
sa_use_torch_pch(data_bench)

add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE sa_train benchmark::benchmark)
sa_use_torch_pch(model_bench)

add_executable(infer_bench infer_bench.cpp)
target_link_libraries(infer_bench PRIVATE sa_infer)
sa_use_torch_pch(infer_bench)

add_executable(eval_bench eval_bench.cpp)
target_link_libraries(eval_bench PRIVATE sa_eval)
sa_use_torch_pch(eval_bench)

add_executable(objective_bench objective_bench.cpp)
target_link_libraries(objective_bench PRIVATE sa_train)
sa_use_torch_pch(objective_bench)

add_executable(stream_bench stream_bench.cpp)
target_link_libraries(stream_bench PRIVATE sa_infer)
sa_use_torch_pch(stream_bench)
