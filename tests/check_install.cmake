# Installs the build into a fresh prefix, then configures, builds and runs tests/install_consumer
# against it with find_package(Frictionless): the package another project would use.
#   cmake -DBUILD=<build dir> -DSRC=<source dir> -DWORK=<scratch dir> -P check_install.cmake
file(REMOVE_RECURSE ${WORK})
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(f bin/granular bin/slider lib/cmake/Frictionless/FrictionlessConfig.cmake include/frictionless/granular/engine/engine.hpp)
  if(NOT EXISTS ${WORK}/prefix/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${SRC}/tests/install_consumer -B ${WORK}/consumer
    -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release)
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer)
run("running the consumer" ${WORK}/consumer/consumer)
# e_N(zeta = 0.98) = 3.276e-3 (the paper's list, Sec. II.A); the slider's mu_D at I_s = 1e-3 is H/lambda = 0.1 plus its O(I_s) rise
if(NOT out MATCHES "e_N 0\\.00327[0-9] mu_D 0\\.10[0-2][0-9]")
  message(FATAL_ERROR "the installed libraries computed something else: ${out}")
endif()
run("the installed granular" ${WORK}/prefix/bin/granular --version)
message(STATUS "installed package works: ${out}")
