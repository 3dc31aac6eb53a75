tampc_library(tampc_smt)
target_link_libraries(tampc_smt ${tampc_smt_VISIBILITY} tampc_wp tampc_world)

# Z3 is not linked: tampc_smt loads the module tampc_z3 (z3/) with dlopen on the first query that
# reaches Z3 (z3_backend.h says why), by its path in the build tree (z3_backend.cpp says why).
# Every executable that links tampc_smt exports its symbols, for the module's references to our
# code, and builds the module, which no link step would ask for.
add_subdirectory(z3)
add_dependencies(tampc_smt tampc_z3)
target_compile_definitions(tampc_smt PRIVATE TAMPC_Z3_MODULE="$<TARGET_FILE:tampc_z3>")
target_link_libraries(tampc_smt PRIVATE ${CMAKE_DL_LIBS})
target_link_options(tampc_smt INTERFACE LINKER:--export-dynamic)
