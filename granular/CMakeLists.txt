# The bead-pack engine in layers, each folder its own library linking only the layers below it
# (docs/architecture.md; scripts/layer_check.py, ctest label docs, refuses an include upwards):
#   simd      - the lane vocabulary (intrinsics), the instruction-set choice
#   model     - the physics written once: vectors, the Lees-Edwards cell, the contact law and its
#               material, grain ids and per-contact memory, the cell law's equations
#   kernels   - the hot loops: pair forces, grain kicks and drifts, the neighbour list
#   engine    - Model / State / Workspace, the step, the backend and the thread team
#   observe   - what is measured: contacts, stress, fabric, bond order; ensemble tables and fits
#   io        - configuration files (.cfg, LAMMPS, XYZ), LAMMPS decks, scene files
#   protocols - procedures O, D, S and FIRE
#   workflow  - campaigns (plans, the process scheduler, MPI)
#   cli       - the `granular` program: one file per subcommand
# OpenMP is optional: without it the engine runs one thread and refuses --threads > 1.
find_package(OpenMP COMPONENTS CXX)
find_package(toml11 REQUIRED)

# A layer's library is every .cpp of its folder (a new file joins its layer when cmake reruns).
function(granular_layer name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(granular_${name} STATIC ${sources})
  target_include_directories(granular_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/frictionless>)
  target_compile_options(granular_${name} PRIVATE $<$<CONFIG:Release>:-O3>)
  set_target_properties(granular_${name} PROPERTIES EXPORT_NAME granular_${name})
endfunction()

granular_layer(simd simd)
granular_layer(model model)
target_link_libraries(granular_model PUBLIC granular_simd frictionless_common)
granular_layer(kernels kernels)
target_link_libraries(granular_kernels PUBLIC granular_model)
granular_layer(core engine)
target_link_libraries(granular_core PUBLIC granular_kernels)
if(OpenMP_CXX_FOUND)
  target_link_libraries(granular_core PUBLIC OpenMP::OpenMP_CXX)
endif()
granular_layer(observe observe)
target_link_libraries(granular_observe PUBLIC granular_core)
granular_layer(io io)
target_link_libraries(granular_io PUBLIC granular_observe toml11::toml11)
granular_layer(protocols protocols)
target_link_libraries(granular_protocols PUBLIC granular_io)
granular_layer(workflow workflow)
target_link_libraries(granular_workflow PUBLIC granular_protocols)

# the vectorised force loop: sqrt without errno (so it vectorises), omp simd even without OpenMP
set_source_files_properties(kernels/pair_forces.cpp kernels/grain_kernels.cpp kernels/neighbor_list.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fopenmp-simd;-Wno-psabi")
set_source_files_properties(io/scene.cpp PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)

# The whole engine (every layer) under one name: what the programs, the tests and an installed
# package's users link (frictionless::granular).
add_library(granular_engine INTERFACE)
target_link_libraries(granular_engine INTERFACE granular_workflow)
set_target_properties(granular_engine PROPERTIES EXPORT_NAME granular)
add_library(frictionless::granular ALIAS granular_engine)
set(GRANULAR_LAYER_TARGETS granular_simd granular_model granular_kernels granular_core granular_observe granular_io
    granular_protocols granular_workflow PARENT_SCOPE)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)  # main and one file per subcommand
add_executable(granular ${cli_sources})
target_link_libraries(granular PRIVATE granular_engine CLI11::CLI11)
# The subcommand files all include the heavy header-only CLI11: compile them as one unit.
set_target_properties(granular PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
