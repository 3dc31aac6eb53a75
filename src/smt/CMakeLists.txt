# Z3 is linked privately: no header outside src/smt includes z3++.h.
tampc_library(tampc_smt)
target_link_libraries(tampc_smt ${tampc_smt_VISIBILITY} tampc_wp tampc_world)
if(tampc_smt_VISIBILITY STREQUAL "PUBLIC")
  target_link_libraries(tampc_smt PRIVATE PkgConfig::Z3)
endif()
