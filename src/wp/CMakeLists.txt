tampc_library(tampc_wp
  formula.cpp
  subst.cpp
  simplify.cpp
  print.cpp
  wp.cpp
  obligations.cpp)
target_link_libraries(tampc_wp PUBLIC tampc_frontend)
