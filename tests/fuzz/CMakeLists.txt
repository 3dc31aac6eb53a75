# libFuzzer targets (docs/fuzzing.md), built only with -DTAMPC_FUZZ=ON (clang). One executable
# fuzz_<name> per target, from <name>.cpp; its seed corpus is corpus/<name>/, and scripts/fuzz
# runs every target that has a corpus folder. `cmake --build B --target fuzz` builds them all.
add_custom_target(fuzz)

# tampc_fuzz_target(NAME SOURCE LIBRARIES... [SOURCES extra.cpp...])
function(tampc_fuzz_target name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "SOURCES")
  add_executable(fuzz_${name} ${source} fuzz_input.cpp ${arg_SOURCES})
  target_compile_options(fuzz_${name} PRIVATE ${TAMPC_WARNINGS})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE TAMPC_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${arg_UNPARSED_ARGUMENTS})
  add_dependencies(fuzz fuzz_${name})
endfunction()

tampc_fuzz_target(outline outline.cpp tampc_frontend)
tampc_fuzz_target(world_thesis world.cpp tampc_world)
tampc_fuzz_target(world_native world.cpp tampc_world)
tampc_fuzz_target(plan_json plan_json.cpp tampc_runtime)
tampc_fuzz_target(plan plan.cpp tampc_runtime)
# The `wp --stmt` command itself, without main.cpp (the target defines bundledRoot).
tampc_fuzz_target(wp_fragment wp_fragment.cpp tampc_smt tampc_wp
                  SOURCES ${PROJECT_SOURCE_DIR}/src/cli/cmd_wp.cpp ${PROJECT_SOURCE_DIR}/src/cli/args.cpp
                          ${PROJECT_SOURCE_DIR}/src/cli/output.cpp)
