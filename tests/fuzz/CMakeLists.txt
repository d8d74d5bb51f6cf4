# tests/fuzz: libFuzzer harnesses (a separate clang build, -DELBOW_FUZZ=ON: tests/fuzz/run.sh),
# the corpus/regression replay (normal build, always) and valgrind memcheck (normal build,
# when valgrind is installed). See tests/fuzz/README.md.

option(ELBOW_FUZZ "build the libFuzzer harnesses fuzz_scene, fuzz_mesh, fuzz_mesh_header and fuzz_output (clang only)" OFF)

set(ELBOW_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

if(ELBOW_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ELBOW_FUZZ=ON needs clang (libFuzzer): configure with CC=clang, "
                        "e.g. tests/fuzz/run.sh (compiler here: ${CMAKE_C_COMPILER_ID})")
  endif()
  set(ELBOW_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # our code is instrumented for coverage and the sanitizers; ODE, assimp and libfyaml are
  # the distribution's uninstrumented builds
  foreach(layer ${ELBOW_LAYERS})
    target_compile_options(${layer} PRIVATE -fsanitize=fuzzer-no-link ${ELBOW_FUZZ_SAN})
  endforeach()
  target_link_options(elbowsim_static INTERFACE -fsanitize=address,undefined)
  target_link_options(elbowsim_shared PRIVATE -fsanitize=address,undefined)
  foreach(h fuzz_scene fuzz_mesh fuzz_mesh_header fuzz_output)
    add_executable(${h} ${h}.c)
    set_target_properties(${h} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(${h} PRIVATE -fsanitize=fuzzer ${ELBOW_FUZZ_SAN})
    target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${h} PRIVATE elbowsim_static)
  endforeach()
  # the header harness logging every PLY input to $FUZZ_LOG (replay: fuzz_replay --log FILE)
  add_executable(fuzz_mesh_header_log fuzz_mesh_header.c)
  set_target_properties(fuzz_mesh_header_log PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_definitions(fuzz_mesh_header_log PRIVATE ELBOW_FUZZ_LOG_INPUTS=1)
  target_compile_options(fuzz_mesh_header_log PRIVATE -fsanitize=fuzzer ${ELBOW_FUZZ_SAN})
  target_link_options(fuzz_mesh_header_log PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_mesh_header_log PRIVATE elbowsim_static)
endif()

if(ELBOW_BUILD_TESTS)
  # every corpus file and saved crash input through the harness code (tests/fuzz/replay.c)
  add_executable(fuzz_replay replay.c)
  set_target_properties(fuzz_replay PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(fuzz_replay PRIVATE elbowsim_static)
  add_test(NAME fuzz_replay COMMAND fuzz_replay WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

  # valgrind memcheck of a short default run and of an error path; pointless (and failing)
  # on a sanitizer build, whose shadow memory valgrind cannot run
  find_program(ELBOW_VALGRIND valgrind)
  if(ELBOW_VALGRIND AND NOT ELBOW_SANITIZE AND NOT ELBOW_FUZZ AND ELBOW_WITH_PLOT)
    add_test(NAME test_valgrind
             COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_valgrind.sh $<TARGET_FILE:elbowsim>
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(test_valgrind PROPERTIES LABELS slow TIMEOUT 600)
    # the mesh corpora and every regression under memcheck: assimp is not instrumented, so a
    # write past (or into freed) assimp memory is invisible to fuzz_replay and the ASan
    # harnesses, but not to valgrind (regressions/header-assimp-ply-duplicate-*-overflow); ~3 s
    add_test(NAME fuzz_replay_valgrind
             COMMAND ${ELBOW_VALGRIND} -q --error-exitcode=9 $<TARGET_FILE:fuzz_replay> tests/fuzz/regressions
                     tests/fuzz/corpus_mesh_header tests/fuzz/corpus_mesh
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(fuzz_replay_valgrind PROPERTIES TIMEOUT 300)
  endif()
endif()
