tampc_library(tampc_wp)
target_link_libraries(tampc_wp PUBLIC tampc_frontend)
