tampc_library(tampc_world
  world.cpp
  names.cpp
  routes.cpp
  builder.cpp
  thesis_format.cpp
  native_format.cpp
  loader.cpp
  print_summary.cpp
  print_json.cpp
  print_tp.cpp
  layout.cpp
  print_svg.cpp)
target_link_libraries(tampc_world PUBLIC tampc_frontend PRIVATE nlohmann_json::nlohmann_json)
