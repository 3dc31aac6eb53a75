# One file per subcommand; main.cpp only parses arguments and dispatches.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The viewer page (viewer.html) is compiled in as one string, so a written page needs no file
# beside the binary. It is generated at configure time; editing viewer.html re-runs CMake.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html viewer_html)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.h.new
     "#pragma once\n// Generated from src/cli/viewer.html by src/cli/CMakeLists.txt.\n"
     "namespace tampc::cli {\ninline constexpr const char* kViewerPage = R\"tampc_viewer(${viewer_html})tampc_viewer\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/viewer_page.h.new ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/viewer_page.h
               COPYONLY)  # unchanged text keeps its timestamp, so nothing recompiles
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html)
add_executable(tampc main.cpp args.cpp output.cpp html.cpp ${command_sources})
target_include_directories(tampc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tampc PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(tampc PRIVATE ${TAMPC_WARNINGS})
target_include_directories(tampc PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tampc PRIVATE tampc_runtime tampc_smt tampc_wp tampc_world tampc_frontend)
target_compile_definitions(tampc PRIVATE TAMPC_VERSION="${PROJECT_VERSION}"
                                         TAMPC_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
