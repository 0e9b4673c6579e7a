add_library(sa_data INTERFACE)
target_link_libraries(sa_data INTERFACE sa_core)
