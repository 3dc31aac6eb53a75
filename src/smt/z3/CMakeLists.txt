# Every file that includes z3++.h, as a module that tampc_smt loads (z3_backend.h). Its undefined
# references to our own code resolve against the executable that loads it, so none of our static
# libraries is linked in here a second time (a second copy of their code and globals).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tampc_z3 MODULE ${sources})
target_include_directories(tampc_z3 PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(tampc_z3 PRIVATE ${TAMPC_WARNINGS})
target_link_libraries(tampc_z3 PRIVATE PkgConfig::Z3 fmt::fmt)
