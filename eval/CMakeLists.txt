add_library(sa_eval
  breakdown.cpp
  clip_scores.cpp
  constraint_errors.cpp
  evaluate.cpp
  fgd.cpp
  frechet.cpp
  genea.cpp
  gesture_peaks.cpp
  interaction.cpp
  metrics.cpp
  metrics_markdown.cpp)
target_link_libraries(sa_eval PUBLIC sa_scene sa_data nlohmann_json::nlohmann_json)
sa_use_torch_pch(sa_eval)
