# Z3 is linked privately: no header outside src/smt includes z3++.h, and only the files in z3/ do.
tampc_library(tampc_smt)
file(GLOB z3_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/z3/*.cpp)
target_sources(tampc_smt PRIVATE ${z3_sources})
target_link_libraries(tampc_smt PUBLIC tampc_wp tampc_world PRIVATE PkgConfig::Z3)
