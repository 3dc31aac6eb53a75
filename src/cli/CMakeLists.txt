# One file per subcommand; main.cpp only parses arguments and dispatches.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(tampc main.cpp args.cpp output.cpp ${command_sources})
target_compile_options(tampc PRIVATE ${TAMPC_WARNINGS})
target_include_directories(tampc PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tampc PRIVATE tampc_runtime tampc_smt tampc_wp tampc_world tampc_frontend)
target_compile_definitions(tampc PRIVATE TAMPC_VERSION="${PROJECT_VERSION}"
                                         TAMPC_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
