# OpenMP is optional: without it the engine runs one thread and refuses --threads > 1.
find_package(OpenMP COMPONENTS CXX)
find_package(toml11 REQUIRED)
add_library(granular_engine STATIC backend.cpp contact_memory.cpp hertz_contact.cpp neighbor_list.cpp simd_target.cpp pair_forces.cpp grain_kernels.cpp engine.cpp analysis.cpp configuration.cpp
  procedure_o.cpp procedure_d.cpp procedure_s.cpp scene.cpp ensemble.cpp campaign.cpp lammps_deck.cpp)
target_include_directories(granular_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/frictionless>)
set_target_properties(granular_engine PROPERTIES EXPORT_NAME granular)
add_library(frictionless::granular ALIAS granular_engine)
target_link_libraries(granular_engine PUBLIC frictionless_common toml11::toml11)
if(OpenMP_CXX_FOUND)
  target_link_libraries(granular_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_options(granular_engine PRIVATE $<$<CONFIG:Release>:-O3>)
# the vectorised force loop: sqrt without errno (so it vectorises), omp simd even without OpenMP
set_source_files_properties(pair_forces.cpp grain_kernels.cpp neighbor_list.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fopenmp-simd;-Wno-psabi")
set_source_files_properties(scene.cpp PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)

add_executable(granular main.cpp cli/registry.cpp cli/report.cpp cli/prepare.cpp cli/collide.cpp
  cli/analyze.cpp cli/bench.cpp cli/shear.cpp cli/sweep.cpp cli/static.cpp cli/campaign.cpp cli/export_lammps.cpp cli/nve.cpp cli/fit.cpp)
target_link_libraries(granular PRIVATE granular_engine CLI11::CLI11)
# The subcommand files all include the heavy header-only CLI11: compile them as one unit.
set_target_properties(granular PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
