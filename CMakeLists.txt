cmake_minimum_required(VERSION 3.20)
project(elbowsim VERSION 0.1.0 LANGUAGES C)

# --- options ---------------------------------------------------------------------------
option(ELBOW_WERROR     "treat warnings as errors" OFF)
option(ELBOW_SANITIZE   "build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ELBOW_BUILD_TESTS "build the test suite" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE     REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(ASSIMP  REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(FYAML   REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(PNG     REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(NLOPT   REQUIRED IMPORTED_TARGET nlopt) # static optimisation (src/staticopt.c)
pkg_check_modules(GSL     REQUIRED IMPORTED_TARGET gsl)   # landmark fits (src/landmark_fit.c), sweep designs and sensitivities
pkg_check_modules(QHULL   REQUIRED IMPORTED_TARGET qhull_r) # convex hulls, reentrant Qhull (src/hull.c)
option(ELBOW_WITH_HDF5 "timeseries.h5 output (output.format: [hdf5], src/output_hdf5.c)" ON)
if(ELBOW_WITH_HDF5)
  pkg_check_modules(HDF5  REQUIRED IMPORTED_TARGET hdf5) # Debian libhdf5-dev (serial)
  pkg_check_modules(ZLIB  REQUIRED IMPORTED_TARGET zlib) # the chunks' deflate streams (src/output_hdf5.c)
endif()

# dReal must match the installed library: Debian's ODE is double precision and its
# precision.h defines dDOUBLE itself, so we pass no precision define.
pkg_get_variable(ODE_PRECISION ode precision)
if(NOT ODE_PRECISION STREQUAL "dDOUBLE")
  message(FATAL_ERROR "elbowsim needs double-precision ODE, pkg-config says '${ODE_PRECISION}'")
endif()

# --- compile flags shared by every target --------------------------------------------
add_library(elbow_flags INTERFACE)
target_compile_options(elbow_flags INTERFACE
  -Wall -Wextra -pedantic -Wmissing-prototypes -Wvla -Wimplicit-fallthrough
  # determinism: no fused multiply-add contraction, never -ffast-math
  -ffp-contract=off)
if(ELBOW_WERROR)
  target_compile_options(elbow_flags INTERFACE -Werror)
endif()
if(ELBOW_SANITIZE)
  target_compile_options(elbow_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(elbow_flags INTERFACE -fsanitize=address,undefined)
endif()

# --- libraries, by layer (src/ is flat; the layer of each file is set here) -------------
#   core  elbow_core  the model, the simulation, paths, laws: ODE and libm only
#   io    elbow_io    scene files, meshes, run folders: + libfyaml, assimp, libpng
#   viz   elbow_viz   rendering (OSMesa, libpng) and plots (PLplot), each optional
#   app   run.c (the run driver) and the public C API (api.c), then main.c (the CLI)
# A layer includes headers of its own and lower layers only. libelbowsim (shared and static)
# holds every layer; the CLI, the tests and the benchmarks link the static one.
option(ELBOW_WITH_RENDER "OSMesa frames and video (src/render.c); OFF: frames exit 8" ON)
option(ELBOW_WITH_PLOT   "PLplot figures (src/plot.c); OFF: runs skip their figures" ON)

set(ELBOW_LIB_DEFINES _POSIX_C_SOURCE=200809L _XOPEN_SOURCE=700 ELBOW_VERSION="${PROJECT_VERSION}"
  ELBOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ELBOW_ODE_VERSION="${ODE_VERSION}" ELBOW_ASSIMP_VERSION="${ASSIMP_VERSION}")

# one object library per layer, compiled once, position independent (for the shared
# library), symbols hidden unless marked ELBOW_API (include/elbowsim/elbowsim.h)
function(elbow_layer name)
  add_library(${name}_obj OBJECT ${ARGN})
  set_target_properties(${name}_obj PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
  target_include_directories(${name}_obj PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_compile_definitions(${name}_obj PUBLIC ${ELBOW_LIB_DEFINES})
  target_link_libraries(${name}_obj PUBLIC elbow_flags)
endfunction()

# muscle laws: one file per law, src/law_<name>.c, compiled by this glob (muscle_law.h lists them)
file(GLOB ELBOW_LAW_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/law_*.c)
elbow_layer(elbow_core
  ${ELBOW_LAW_SOURCES}
  src/muscle_law.c  # the registry of muscle laws (function-pointer classes)
  src/neuron.c      # the non-spiking integrate-and-fire neuron (pure)
  src/wrap.c        # pure wrap-surface geometry (cylinder, sphere)
  src/schema.c      # schema machinery: defaults, writer, struct checks, reference (no parser)
  src/scene_schema.c # the tables of every scene section (one line per key), model_init
  src/interrupt.c   # the SIGINT/SIGTERM flag (set by the handlers, read by every long loop)
  src/mesh_data.c   # the Mesh value type: default placement, free (no assimp)
  src/massprops.c   # mesh mass properties through ODE
  src/model.c       # model defaults and derived quantities
  src/path.c        # muscle path geometry (via points, wrapping)
  src/kinematics.c  # coordinates -> body poses (pure forward kinematics)
  src/sim.c         # ElbowModel -> ODE state, staged step, coordinates, residuals
  src/reactions.c   # joint reaction forces from ODE joint feedback
  src/invdyn.c      # inverse dynamics through ODE, zero-lag low-pass, muscle capacity
  src/landmark_fit.c # similarity / affine / thin-plate-spline landmark fits (GSL)
  src/model_check.c # misplacement checks, muscle-tendon lengths at a pose, tendon slack fitting
  src/model_report.c # the model report: mass properties with their sources, anthropometry
)
target_link_libraries(elbow_core_obj PUBLIC PkgConfig::ODE PkgConfig::GSL m)

elbow_layer(elbow_io
  src/schema_read.c # schema machinery: YAML tree -> struct through a section's table
  src/stree.c       # YAML -> position-carrying tree, includes, --set (libfyaml)
  src/scene.c       # scene tree -> ElbowModel, validated; resolved-scene writer
  src/mesh.c        # assimp import and mesh topology checks
  src/model_meshes.c # model_finalize: load the meshes, then model_derive (core)
  src/output.c      # run folder, CSV, metadata
  src/landmarks.c   # 3D Slicer markups files (.mrk.json, .fcsv) -> landmarks
  src/hull.c        # convex hull of a mesh (Qhull), for mass_from: convex_hull

  src/numfmt.c      # shortest round-trip text of a double (the CSV's numbers)
  src/module_loader.c # finds and dlopens the optional modules (renderer, figures, HDF5)
  # timeseries.h5: written by the module elbowsim-hdf5.so (below), loaded on the first file
  $<IF:$<BOOL:${ELBOW_WITH_HDF5}>,src/output_hdf5_loader.c,src/output_hdf5_off.c>
)
target_link_libraries(elbow_io_obj PUBLIC elbow_core_obj PkgConfig::FYAML PkgConfig::ASSIMP PkgConfig::PNG PkgConfig::QHULL ${CMAKE_DL_LIBS})
include(GNUInstallDirs)
target_compile_definitions(elbow_io_obj PRIVATE ELBOW_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
  ELBOW_MODULE_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/elbowsim" ELBOW_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}")
if(ELBOW_WITH_HDF5)
  target_compile_definitions(elbow_io_obj PUBLIC ELBOW_HAVE_HDF5)
endif()

# OSMesa only: never find_package(OpenGL); linking libGL/libOpenGL before OSMesa turns every
# GL call into a silent no-op (render_create detects it: GL_RENDERER is NULL).
set(ELBOW_VIZ_SOURCES src/frame_writer.c) # PNG frames on worker threads (libpng)
set(ELBOW_VIZ_LIBS PkgConfig::PNG)
if(ELBOW_WITH_RENDER)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  # the renderer is a module loaded on first use (src/render_loader.c): OSMesa brings LLVM,
  # whose loading a process that draws no frame should not pay
  list(APPEND ELBOW_VIZ_SOURCES src/render_loader.c src/render_video.c)
  list(APPEND ELBOW_VIZ_LIBS ${CMAKE_DL_LIBS} PkgConfig::PNG)
else()
  list(APPEND ELBOW_VIZ_SOURCES src/render_off.c) # every render call fails with exit 8
endif()
if(ELBOW_WITH_PLOT)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
  # PLplot figures: made by the module elbowsim-plot.so (below), loaded on the first figure
  list(APPEND ELBOW_VIZ_SOURCES src/plot_loader.c)
else()
  list(APPEND ELBOW_VIZ_SOURCES src/plot_off.c) # figures skipped with a warning
endif()
elbow_layer(elbow_viz ${ELBOW_VIZ_SOURCES})
target_link_libraries(elbow_viz_obj PUBLIC elbow_core_obj ${ELBOW_VIZ_LIBS})

elbow_layer(elbow_app
  src/run.c         # the run driver shared by the CLI, tests and benchmarks
  src/api.c         # the public C API (include/elbowsim/elbowsim.h)
  src/staticopt.c   # static optimisation: NLopt SLSQP per frame, reserve actuators
  src/study.c       # inverse-dynamics, static-opt and hold-loads commands: motion files, outputs
  src/paper.c       # paper-report: the paper's section VI experiments against its statements
  src/register.c    # elbowsim register: a template model mapped onto the user's bones by landmark fits
  src/report.c      # the run report page: report.html of a run folder
  src/sweep.c       # sweep designs, resumable sweep folders, local workers, Slurm job arrays
  src/sweep_folder.c # a sweep folder on disk: row states, design.csv, sweep-status
  src/gather.c      # a sweep's table, series, figures and sensitivities
)
target_link_libraries(elbow_app_obj PUBLIC elbow_io_obj elbow_viz_obj PkgConfig::NLOPT PkgConfig::GSL)

# the layers as static libraries of their own (a program may link the core alone). Linking
# an object library directly adds its objects; its dependencies pass only their usage
# requirements (include paths, defines, third-party libraries), so no object is doubled.
add_library(elbow_core STATIC)
target_link_libraries(elbow_core PUBLIC elbow_core_obj)
add_library(elbow_io STATIC)
target_link_libraries(elbow_io PUBLIC elbow_io_obj elbow_core)
add_library(elbow_viz STATIC)
target_link_libraries(elbow_viz PUBLIC elbow_viz_obj elbow_core)
set(ELBOW_LAYERS elbow_core_obj elbow_io_obj elbow_viz_obj elbow_app_obj)

# libelbowsim: every layer, shared (the public API exported, SONAME libelbowsim.so.0.1 while the version is 0.x) and
# static (every symbol, for the CLI, the tests and the benchmarks)
add_library(elbowsim_shared SHARED)
set_target_properties(elbowsim_shared PROPERTIES OUTPUT_NAME elbowsim
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_link_libraries(elbowsim_shared PRIVATE ${ELBOW_LAYERS})
target_link_options(elbowsim_shared PRIVATE -Wl,--no-undefined)
add_library(elbowsim_static STATIC)
set_target_properties(elbowsim_static PROPERTIES OUTPUT_NAME elbowsim)
target_link_libraries(elbowsim_static PUBLIC ${ELBOW_LAYERS})

# the renderer module (src/render_loader.c loads it): render.c with its own copy of the core
# and io code it reads (static, hidden), OSMesa and libpng
if(ELBOW_WITH_RENDER)
  add_library(elbowsim_render MODULE src/render.c src/render_module.c src/frame_writer.c)
  set_target_properties(elbowsim_render PROPERTIES OUTPUT_NAME elbowsim-render PREFIX ""
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(elbowsim_render PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_compile_definitions(elbowsim_render PRIVATE ${ELBOW_LIB_DEFINES})
  target_link_libraries(elbowsim_render PRIVATE elbow_flags elbow_io elbow_core PkgConfig::OSMESA PkgConfig::PNG)
  target_link_options(elbowsim_render PRIVATE -Wl,--no-undefined)
endif()

# the figures module (src/plot_loader.c loads it): plot.c with its own copy of the io code it
# reads (static, hidden) and PLplot
if(ELBOW_WITH_PLOT)
  add_library(elbowsim_plot MODULE src/plot.c src/plot_module.c)
  set_target_properties(elbowsim_plot PROPERTIES OUTPUT_NAME elbowsim-plot PREFIX ""
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(elbowsim_plot PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_compile_definitions(elbowsim_plot PRIVATE ${ELBOW_LIB_DEFINES})
  target_link_libraries(elbowsim_plot PRIVATE elbow_flags elbow_io elbow_core elbow_io PkgConfig::PLPLOT)
  target_link_options(elbowsim_plot PRIVATE -Wl,--no-undefined)
endif()

# the HDF5 module (src/output_hdf5_loader.c loads it): output_hdf5.c with its own copy of the io
# code it reads (static, hidden: the column groups) and libhdf5
if(ELBOW_WITH_HDF5)
  add_library(elbowsim_hdf5 MODULE src/output_hdf5.c src/output_hdf5_module.c)
  set_target_properties(elbowsim_hdf5 PROPERTIES OUTPUT_NAME elbowsim-hdf5 PREFIX ""
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(elbowsim_hdf5 PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_compile_definitions(elbowsim_hdf5 PRIVATE ${ELBOW_LIB_DEFINES} ELBOW_HAVE_HDF5)
  target_link_libraries(elbowsim_hdf5 PRIVATE elbow_flags elbow_io elbow_core elbow_io PkgConfig::HDF5 PkgConfig::ZLIB) # (io and core refer to each other)
  target_link_options(elbowsim_hdf5 PRIVATE -Wl,--no-undefined)
endif()

add_executable(elbowsim src/main.c)
set_target_properties(elbowsim PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(elbowsim PRIVATE elbowsim_static)

# --- install: library, CLI, public header, pkg-config file ------------------------------
include(GNUInstallDirs)
install(TARGETS elbowsim elbowsim_shared elbowsim_static
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(ELBOW_WITH_RENDER)
  install(TARGETS elbowsim_render LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/elbowsim)
endif()
if(ELBOW_WITH_PLOT)
  install(TARGETS elbowsim_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/elbowsim)
  add_dependencies(elbowsim elbowsim_plot) # (the CLI loads it: built with it)
endif()
if(ELBOW_WITH_HDF5)
  install(TARGETS elbowsim_hdf5 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/elbowsim)
  add_dependencies(elbowsim elbowsim_hdf5)
endif()
install(FILES include/elbowsim/elbowsim.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/elbowsim)
set(ELBOW_PC_REQUIRES_PRIVATE "ode libfyaml assimp libpng nlopt gsl qhull_r")
if(ELBOW_WITH_HDF5)
  string(APPEND ELBOW_PC_REQUIRES_PRIVATE " hdf5 zlib")
endif()
if(ELBOW_WITH_PLOT)
  string(APPEND ELBOW_PC_REQUIRES_PRIVATE " plplot")
endif()
# relocatable: the prefix is found from the .pc file's own place, so `cmake --install
# --prefix <any>` gives a working file
file(RELATIVE_PATH ELBOW_PC_UP "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
string(REGEX REPLACE "/$" "" ELBOW_PC_UP "${ELBOW_PC_UP}")
configure_file(elbowsim.pc.in ${CMAKE_BINARY_DIR}/elbowsim.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/elbowsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# mesh generator for the shipped bones (tools/meshgen.c): `elbow_meshgen meshes/`
add_executable(elbow_meshgen tools/meshgen.c)
set_target_properties(elbow_meshgen PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(elbow_meshgen PRIVATE elbow_flags m)

# --- tests -----------------------------------------------------------------------------
if(ELBOW_BUILD_TESTS)
  enable_testing()
  function(elbow_add_test name)
    add_executable(${name} tests/${name}.c)
    set_target_properties(${name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_include_directories(${name} PRIVATE tests)
    target_link_libraries(${name} PRIVATE elbowsim_static)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endfunction()
  elbow_add_test(test_muscle)
  elbow_add_test(test_numfmt)
  # the same test on numfmt.c's portable digit writer (the SSE2 one is the default on x86-64)
  add_executable(test_numfmt_scalar tests/test_numfmt.c src/numfmt.c)
  set_target_properties(test_numfmt_scalar PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_definitions(test_numfmt_scalar PRIVATE NUMFMT_SCALAR)
  target_include_directories(test_numfmt_scalar PRIVATE tests src)
  target_link_libraries(test_numfmt_scalar PRIVATE elbow_flags m pthread)
  add_test(NAME test_numfmt_scalar COMMAND test_numfmt_scalar WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # numfmt.c's fast path against its general path (the file includes src/numfmt.c)
  add_executable(test_numfmt_paths tests/test_numfmt_paths.c)
  set_target_properties(test_numfmt_paths PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(test_numfmt_paths PRIVATE tests src)
  target_link_libraries(test_numfmt_paths PRIVATE elbow_flags m pthread)
  add_test(NAME test_numfmt_paths COMMAND test_numfmt_paths WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  elbow_add_test(test_muscle_law)
  elbow_add_test(test_degroote)
  elbow_add_test(test_mesh)
  elbow_add_test(test_sim)
  elbow_add_test(test_path)
  elbow_add_test(test_kinematics)
  elbow_add_test(test_paper)
  elbow_add_test(test_schema)
  elbow_add_test(test_api)
  if(NOT ELBOW_WITH_RENDER)
    target_compile_definitions(test_api PRIVATE ELBOW_TEST_NO_RENDER) # elbowsim_sim_render returns 8
    target_compile_definitions(test_schema PRIVATE ELBOW_TEST_NO_RENDER) # render_check_def accepts all
  endif()
  elbow_add_test(test_reactions)
  elbow_add_test(test_invdyn)
  elbow_add_test(test_staticopt)
  elbow_add_test(test_physio_arm)
  elbow_add_test(test_published_arm) # moment arms, passive and maximum moments against tests/data/published
  elbow_add_test(test_register)
  if(ELBOW_WITH_HDF5)
    add_test(NAME test_hdf5 COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_hdf5.sh $<TARGET_FILE:elbowsim> ${CMAKE_SOURCE_DIR})
    # the module's shuffle, compiled into the test (output_hdf5.c lives in elbowsim-hdf5.so)
    elbow_add_test(test_hdf5_shuffle)
    target_sources(test_hdf5_shuffle PRIVATE src/output_hdf5.c)
    target_link_libraries(test_hdf5_shuffle PRIVATE PkgConfig::HDF5 PkgConfig::ZLIB)
  endif()
  add_test(NAME test_include_graph COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_include_graph.sh)
  add_test(NAME test_schema_doc COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_schema_doc.sh $<TARGET_FILE:elbowsim> ${CMAKE_SOURCE_DIR}/README.md)
  add_test(NAME test_paper_doc COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_paper_doc.sh $<TARGET_FILE:elbowsim> ${CMAKE_SOURCE_DIR}/README.md
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # the core alone links with ODE and libm only (no io, viz or app symbol reachable)
  add_executable(test_layers tests/test_layers.c)
  set_target_properties(test_layers PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(test_layers PRIVATE elbow_core)
  add_test(NAME test_layers COMMAND test_layers WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME test_headers COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_headers.sh ${CMAKE_SOURCE_DIR})
  if(ELBOW_WITH_RENDER)
    elbow_add_test(test_render)
  endif()
  if(ELBOW_WITH_PLOT)
    elbow_add_test(test_plot)
  endif()
  if(ELBOW_WITH_RENDER AND ELBOW_WITH_PLOT)
    # both drive the CLI through frames and figures
    add_test(NAME test_cli COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_cli.sh $<TARGET_FILE:elbowsim>)
    add_test(NAME test_output COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_output.sh $<TARGET_FILE:elbowsim>)
    # frames piped raw to ffmpeg (--video): the mp4 against the PNG frames, failures, signals
    add_test(NAME test_video COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_video.sh $<TARGET_FILE:elbowsim>)
    # sweeps: designs, validation, resume, workers, the Slurm script run by hand, gather
    add_test(NAME test_sweep COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_sweep.sh $<TARGET_FILE:elbowsim>)
    # the same on a real single-node Slurm (slurm-wlm + munge) started by the test
    add_test(NAME test_slurm COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_slurm.sh $<TARGET_FILE:elbowsim>)
  else()
    add_test(NAME test_no_viz COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_no_viz.sh $<TARGET_FILE:elbowsim>
             ${ELBOW_WITH_RENDER} ${ELBOW_WITH_PLOT} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endif()
  elbow_add_test(test_scene)
  elbow_add_test(test_model_check) # imperfect meshes, hulls, model report, misplacement warnings, lengths
  # a change detector, not a physics test: every shipped scene's CSV bytes against
  # tests/golden/trajectories.sha256 (regenerate with --update when a change is intended)
  add_test(NAME test_golden_change_detector COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_golden.sh $<TARGET_FILE:elbowsim>)
  elbow_add_test(test_nofollow)
  add_test(NAME test_bad_input COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_bad_input.sh $<TARGET_FILE:elbowsim>)
  # every subcommand's --help names every option its parser accepts (issue 17)
  add_test(NAME test_help COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_help.sh $<TARGET_FILE:elbowsim> ${CMAKE_SOURCE_DIR})
  # OpenSim Storage out (--format sto), parsed by a reader of the documented format; .sto/.mot motions in
  add_test(NAME test_sto COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_sto.sh $<TARGET_FILE:elbowsim>)
  # a run folder moved elsewhere (its project deleted) re-runs from its resolved scene bit for bit
  add_test(NAME test_portable_run COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_portable_run.sh $<TARGET_FILE:elbowsim>)
  if(ELBOW_WITH_RENDER AND ELBOW_WITH_PLOT)
    # report.html in headless chromium (a test dependency: fails, never skips, without it)
    # every shell example of the README, in order, in an overlay scratch copy of the tree
    add_test(NAME test_readme_examples COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_readme_examples.sh)
    # progress lines (ETA, frames, bytes; off a terminal every ELBOW_PROGRESS_INTERVAL_S), sweeps, --quiet
    add_test(NAME test_progress COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_progress.sh $<TARGET_FILE:elbowsim>)
    add_test(NAME test_report COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_report.sh $<TARGET_FILE:elbowsim>)
  endif()
  # install into a temporary prefix, build examples/hold_pose.c against it with pkg-config,
  # run it: it must hold 90 deg against a 2 kg load step. Not on a sanitizer build: a plain
  # `cc` program cannot load a library built with -fsanitize (the runtime must come first).
  if(NOT ELBOW_SANITIZE)
    add_test(NAME test_install_example
             COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_install_example.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    # `cmake --install` of this build folder (also python_test_install): one at a time, as both
    # write the folder's install_manifest.txt
    set_tests_properties(test_install_example PROPERTIES RESOURCE_LOCK cmake_install_of_build)
  endif()
endif()

# the Python package (python/): Debian's interpreter and numpy; skipped with a message when
# the Python development files or numpy are missing (scripts/setup.sh installs them)
option(ELBOW_WITH_PYTHON "the elbowsim Python package (python/)" ON)
if(ELBOW_WITH_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the package is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    add_subdirectory(python)
  else()
    message(WARNING "elbowsim: no Python package (needs python3-dev and python3-numpy; scripts/setup.sh installs them)")
  endif()
endif()

# benchmarks (bench/) and fuzzing harnesses (tests/fuzz/) keep their own CMake files
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
