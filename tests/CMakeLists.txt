# Unit tests: one doctest executable per phase, built from tests/unit/<phase>/*.cpp, with
# doctest's main compiled once for all of them.
add_library(tampc_doctest_main OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/unit/doctest_main.cpp)
target_link_libraries(tampc_doctest_main PRIVATE doctest::doctest)
# The test code itself is compiled without optimisation: the libraries it calls keep theirs
# (where the time goes), and the doctest-heavy sources were half of the sanitizer build's 27
# CPU-minutes at -O1 (a third less compile time for them with GCC too).
set(TAMPC_TEST_OPTIONS ${TAMPC_WARNINGS} -O0)
target_compile_options(tampc_doctest_main PRIVATE ${TAMPC_TEST_OPTIONS})

function(tampc_unit_tests phase)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${phase}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(unit_${phase} $<TARGET_OBJECTS:tampc_doctest_main> ${sources})
  target_compile_options(unit_${phase} PRIVATE ${TAMPC_TEST_OPTIONS})
  target_link_libraries(unit_${phase} PRIVATE ${ARGN} doctest::doctest)
  target_compile_definitions(unit_${phase} PRIVATE TAMPC_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
  # One CTest test per source file (doctest's --source-file filter), so that `ctest -j` runs the
  # slow property tests beside the rest instead of one after another in a single process.
  foreach(source ${sources})
    get_filename_component(stem ${source} NAME_WE)
    get_filename_component(file ${source} NAME)
    add_test(NAME unit/${phase}/${stem} COMMAND unit_${phase} --source-file=*/${file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endfunction()

tampc_unit_tests(frontend tampc_frontend)
tampc_unit_tests(world tampc_world)
tampc_unit_tests(wp tampc_wp)
tampc_unit_tests(smt tampc_smt)
tampc_unit_tests(runtime tampc_runtime)

# Golden tests: every tests/golden/<suite>/NAME.<ext> is one CTest test (see tests/golden/README.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB_RECURSE golden_inputs CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.tp ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.txt
     ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.case)
foreach(input ${golden_inputs})
  file(RELATIVE_PATH name ${CMAKE_CURRENT_SOURCE_DIR}/golden ${input})
  add_test(NAME golden/${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/run.py
                   --tampc $<TARGET_FILE:tampc> ${input}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# Hostile inputs at every entry point: never a crash or a hang (tests/corpus/run_corpus.py).
add_test(NAME corpus/bad-input
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run_corpus.py $<TARGET_FILE:tampc>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Every diagnostic code in the registry is produced by some fail_* golden file.
add_test(NAME golden/diagnostic-coverage
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/coverage.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The incremental and the global strategy give the same verdicts (and optimal lengths) on every
# golden planning case, but for the exceptions the script lists (tests/golden/strategies.py).
# The sanitizer builds compare the blame suite's cases only (small worlds; the same code paths, a
# fraction of the time: .ci/run has a time budget).
set(strategies_filter "")
if(TAMPC_SANITIZE OR TAMPC_FUZZ)
  set(strategies_filter "blame/")
endif()
add_test(NAME golden/strategies
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/strategies.py --tampc $<TARGET_FILE:tampc>
                 ${strategies_filter}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Two runs of each of some 150 cases, the global ones mostly in Z3: minutes, not seconds.
set_tests_properties(golden/strategies PROPERTIES TIMEOUT 3600)

# Differential: `tampc wp --check` and its `--format smt2` script through z3 agree on every
# shipped program's obligations (tests/differential/wp_smt2_agreement.py). The programs under
# golden/wp/unknown are left out: they are there to time out.
find_program(Z3_EXECUTABLE z3 REQUIRED)
file(GLOB_RECURSE wp_programs CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/outlines/*.tp ${PROJECT_SOURCE_DIR}/examples/*.tp
     ${CMAKE_CURRENT_SOURCE_DIR}/golden/wp/*.tp ${CMAKE_CURRENT_SOURCE_DIR}/differential/*.tp)
list(FILTER wp_programs EXCLUDE REGEX "/golden/wp/unknown/")
# Nor the depth-limit case, whose answer is an error before any obligation (its golden checks
# it), and which is the slowest input of all under the sanitizers.
list(FILTER wp_programs EXCLUDE REGEX "/golden/wp/fail_deep_effect\\.tp$")
# Nor the 3000-assignment sum, a test of time: z3's command line still pops the scope after the
# check, which takes it minutes there.
list(FILTER wp_programs EXCLUDE REGEX "/golden/wp/large/")
add_test(NAME differential/wp-smt2-agrees-with-check
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/differential/wp_smt2_agreement.py
                 --tampc $<TARGET_FILE:tampc> --z3 ${Z3_EXECUTABLE} ${wp_programs}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Property: the passive and the expanded wp give the same verdicts, on the same programs and on
# random small ones (tests/differential/wp_forms_agreement.py). Without the two programs that
# are there because their expanded form is too large (a minute and 900 MB for the `if`s).
# The sanitizer builds check a fifth of the random programs, as the property tests do
# (tests/unit/runtime/test_rng.h): memory errors show on a sample, the normal build runs them all.
set(form_random 60)
if(TAMPC_SANITIZE OR TAMPC_FUZZ)
  set(form_random 12)
endif()
set(form_programs ${wp_programs})
list(FILTER form_programs EXCLUDE REGEX "/golden/wp/(sequential_ifs|long_sequence)\\.tp$")
add_test(NAME differential/wp-passive-agrees-with-expanded
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/differential/wp_forms_agreement.py
                 --tampc $<TARGET_FILE:tampc> --random ${form_random} ${form_programs}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The progress line on a terminal's stderr, erased at the end; none with --quiet or off a terminal.
add_test(NAME cli/progress-line
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/progress_line.py $<TARGET_FILE:tampc>)

# `tampc wp --format latex --standalone` of every shipped program compiles with pdflatex
# (texlive-latex-base, from scripts/install-deps) without a warning or an overfull box
# (tests/latex/standalone.py). Without pdflatex the test fails and says so.
# The sanitizer builds typeset the teaching programs only (the same printing code, a third of
# the time: .ci/run has a time budget).
find_program(PDFLATEX_EXECUTABLE pdflatex)
if(NOT PDFLATEX_EXECUTABLE)
  set(PDFLATEX_EXECUTABLE pdflatex)
endif()
set(latex_programs ${wp_programs})
if(TAMPC_SANITIZE OR TAMPC_FUZZ)
  list(FILTER latex_programs INCLUDE REGEX "/outlines/teaching/")
endif()
add_test(NAME latex/standalone-compiles
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/latex/standalone.py
                 --tampc $<TARGET_FILE:tampc> --pdflatex ${PDFLATEX_EXECUTABLE} ${latex_programs}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# A failed `-o` write leaves the earlier file as it was (tests/cli/failed_write_keeps_file.py).
add_test(NAME cli/failed-write-keeps-file
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/failed_write_keeps_file.py $<TARGET_FILE:tampc>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The HTML viewer in a real browser (tests/browser/README.md): Debian's chromium, headless, driven
# by puppeteer-core, which scripts/install-deps installs into tests/browser/node_modules. The page
# is the same in every build, so the sanitizer build leaves it out.
if(NOT TAMPC_SANITIZE AND NOT TAMPC_FUZZ)
  find_program(NODE_EXECUTABLE node)
  add_test(NAME browser/viewer
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer.test.js --tampc $<TARGET_FILE:tampc>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME browser/serve
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/serve.test.js --tampc $<TARGET_FILE:tampc>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
