# The parser is generated from grammar/Tamp.g4 at build time and never committed.
set(TAMPC_GRAMMAR ${PROJECT_SOURCE_DIR}/grammar/Tamp.g4)
set(TAMPC_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(TAMPC_GENERATED
    ${TAMPC_GENERATED_DIR}/TampLexer.cpp ${TAMPC_GENERATED_DIR}/TampLexer.h
    ${TAMPC_GENERATED_DIR}/TampParser.cpp ${TAMPC_GENERATED_DIR}/TampParser.h)
add_custom_command(
  OUTPUT ${TAMPC_GENERATED}
  COMMAND ${ANTLR4_TOOL} -Dlanguage=Cpp -no-listener -no-visitor -package tampc_generated
          -Xexact-output-dir -o ${TAMPC_GENERATED_DIR} ${TAMPC_GRAMMAR}
  DEPENDS ${TAMPC_GRAMMAR}
  COMMENT "Generating the Tamp parser with ANTLR")

# The generated code is not ours: compile it on its own, without our warning flags.
add_library(tampc_grammar STATIC ${TAMPC_GENERATED_DIR}/TampLexer.cpp ${TAMPC_GENERATED_DIR}/TampParser.cpp)
target_include_directories(tampc_grammar SYSTEM PUBLIC ${TAMPC_GENERATED_DIR} ${ANTLR4_INCLUDE_DIR})
# antlr4_compat/ holds an antlr4-runtime.h that lets clang read the 4.9 runtime's headers (the
# file says why); it must be searched before the runtime's own folder.
target_include_directories(tampc_grammar SYSTEM BEFORE PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/antlr4_compat)
target_link_libraries(tampc_grammar PUBLIC antlr4_static)
target_compile_options(tampc_grammar PRIVATE -w)
# antlr4 4.7.2 writes its token names as u8"..." literals, which are char8_t (not char) in C++20;
# the generated sources are therefore compiled as C++17. Their headers are C++20-clean.
set_target_properties(tampc_grammar PROPERTIES CXX_STANDARD 17)

tampc_library(tampc_frontend)
target_link_libraries(tampc_frontend PUBLIC fmt::fmt PRIVATE tampc_grammar)
