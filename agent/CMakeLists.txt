find_package(CURL REQUIRED)
add_library(sa_agent
  http.cpp
  json_schema.cpp
  llm_client.cpp)
target_link_libraries(sa_agent PUBLIC sa_infer nlohmann_json::nlohmann_json PRIVATE CURL::libcurl)
