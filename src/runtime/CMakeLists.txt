tampc_library(tampc_runtime)
target_link_libraries(tampc_runtime ${tampc_runtime_VISIBILITY} tampc_smt tampc_wp tampc_world nlohmann_json::nlohmann_json)
