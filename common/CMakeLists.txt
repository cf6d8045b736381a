# the build's `git describe`, regenerated at every build (written only when it changes)
set(FL_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(frictionless_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${FL_VERSION_CPP} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${FL_VERSION_CPP} COMMENT "" VERBATIM)
add_library(frictionless_common STATIC
  fixed_step.cpp sundials_integrator.cpp integrator.cpp run_loop.cpp statistics.cpp io.cpp
  parallel_jobs.cpp number_list.cpp provenance.cpp interrupt.cpp ${FL_VERSION_CPP})
add_dependencies(frictionless_common frictionless_version)
target_include_directories(frictionless_common PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/frictionless>)
set_target_properties(frictionless_common PROPERTIES EXPORT_NAME common)
add_library(frictionless::common ALIAS frictionless_common)
find_package(Threads REQUIRED)
target_link_libraries(frictionless_common PUBLIC Threads::Threads
  Eigen3::Eigen nlohmann_json::nlohmann_json
  SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
# --version and the provenance name the release and the build type (only provenance.cpp sees them)
set_property(SOURCE provenance.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  FL_PROJECT_VERSION="${PROJECT_VERSION}" FL_BUILD_TYPE="$<IF:$<CONFIG:>,none,$<CONFIG>>")
