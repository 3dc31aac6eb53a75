tampc_library(tampc_world)
target_link_libraries(tampc_world ${tampc_world_VISIBILITY} tampc_frontend nlohmann_json::nlohmann_json)
