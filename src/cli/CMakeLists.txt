# One file per subcommand; main.cpp only parses arguments and dispatches.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The pages (viewer.html, serve.html) are compiled in as strings, so a written page needs no
# file beside the binary. They are generated at configure time; editing a page re-runs CMake, and
# an unchanged page keeps its header's timestamp, so nothing recompiles.
function(tampc_embed_page html header variable)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${html} text)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${header}.new
       "#pragma once\n// Generated from src/cli/${html} by src/cli/CMakeLists.txt.\n"
       "namespace tampc::cli {\ninline constexpr const char* ${variable} = R\"tampc_page(${text})tampc_page\";\n}\n")
  configure_file(${CMAKE_CURRENT_BINARY_DIR}/${header}.new ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/${header} COPYONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${html})
endfunction()
tampc_embed_page(viewer.html viewer_page.h kViewerPage)
tampc_embed_page(serve.html serve_page.h kServePage)
find_package(Threads REQUIRED)
add_executable(tampc main.cpp args.cpp output.cpp html.cpp progress.cpp subprocess.cpp ${command_sources})
target_include_directories(tampc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tampc PRIVATE nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
# `tampc serve` is a module that cmd_serve.cpp loads (it says why): cpp-httplib, with the
# OpenSSL, zlib and Brotli it is built with, is not mapped by any other command. Its references
# to tampc's own code (Args, runSelf, ...) resolve against the executable, which exports its
# symbols (src/smt/CMakeLists.txt), so no code of ours is linked into it twice.
add_library(tampc_serve MODULE serve_module.cpp)
target_include_directories(tampc_serve PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(tampc_serve PRIVATE ${TAMPC_WARNINGS})
target_link_libraries(tampc_serve PRIVATE nlohmann_json::nlohmann_json Threads::Threads PkgConfig::HTTPLIB)
add_dependencies(tampc tampc_serve)
target_compile_definitions(tampc PRIVATE TAMPC_SERVE_MODULE="$<TARGET_FILE:tampc_serve>")
target_compile_options(tampc PRIVATE ${TAMPC_WARNINGS})
target_include_directories(tampc PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tampc PRIVATE tampc_runtime tampc_smt tampc_wp tampc_world tampc_frontend)
target_compile_definitions(tampc PRIVATE TAMPC_VERSION="${PROJECT_VERSION}"
                                         TAMPC_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
