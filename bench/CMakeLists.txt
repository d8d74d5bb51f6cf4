# Benchmarks (issue #6): build/bench/elbow_bench [--quick]; results in bench/results.md.
# Also registers tests/test_noalloc.c (the step loop and the CSV writer must not allocate).

# the benchmark renders frames: only with the renderer
if(ELBOW_WITH_RENDER)
add_executable(elbow_bench bench.c)
set_target_properties(elbow_bench PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(elbow_bench PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(elbow_bench PRIVATE elbowsim_static)
# the CLI, run as a child for its start-up time and peak memory
target_compile_definitions(elbow_bench PRIVATE ELBOWSIM_EXE="$<TARGET_FILE:elbowsim>"
  ELBOW_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_dependencies(elbow_bench elbowsim)
# anti-aliasing and framing frame rates (issue 17): build/bench/elbow_bench_render_aa [frames]
add_executable(elbow_bench_render_aa bench_render_aa.c)
set_target_properties(elbow_bench_render_aa PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(elbow_bench_render_aa PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(elbow_bench_render_aa PRIVATE elbowsim_static)
# wall and CPU time per drawn frame (issue 16, frames): build/bench/elbow_bench_frames [frames] [antialias]
add_executable(elbow_bench_frames bench_frames.c)
set_target_properties(elbow_bench_frames PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(elbow_bench_frames PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(elbow_bench_frames PRIVATE elbowsim_static)
endif()

# static optimisation per frame (issue 15): build/bench/elbow_bench_staticopt [frames]
add_executable(elbow_bench_staticopt bench_staticopt.c)
set_target_properties(elbow_bench_staticopt PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(elbow_bench_staticopt PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(elbow_bench_staticopt PRIVATE elbowsim_static)

if(ELBOW_BUILD_TESTS)
  add_executable(test_noalloc ${CMAKE_SOURCE_DIR}/tests/test_noalloc.c)
  set_target_properties(test_noalloc PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(test_noalloc PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(test_noalloc PRIVATE elbowsim_static)
  add_test(NAME test_noalloc COMMAND test_noalloc WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# steps per second of one scene (issue 16): build/bench/elbow_step_rate [--steps N] [SCENE];
# bench/vs_mujoco.sh runs it against the MuJoCo harness in bench/mujoco/
add_executable(elbow_step_rate step_rate.c)
set_target_properties(elbow_step_rate PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(elbow_step_rate PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(elbow_step_rate PRIVATE elbowsim_static)

# many simulations at once against the thread count (issue 16, elbowsim_sims_step):
# build/bench/elbow_sims_rate [--sims K] [--steps N] [--threads 1,2,4]
add_executable(elbow_sims_rate sims_rate.c)
set_target_properties(elbow_sims_rate PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(elbow_sims_rate PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(elbow_sims_rate PRIVATE elbowsim_static)
