cmake_minimum_required(VERSION 3.20)
project(Frictionless VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FRICTIONLESS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FRICTIONLESS_TESTS "Build the Catch2 test suite" ON)
option(FRICTIONLESS_FUZZ "Build the libFuzzer harnesses of the readers (clang; scripts/fuzz.sh) instead of the tests" OFF)
option(FRICTIONLESS_WERROR "Warnings are errors, with -Wshadow (the CI sanitizer build uses it)" OFF)

add_compile_options(-Wall -Wextra)
if(FRICTIONLESS_WERROR)
  # GCC 12 reports false maybe-uninitialized warnings inside <regex> and <functional> when
  # inlining under the sanitizers: shown, not fatal
  add_compile_options(-Werror -Wshadow -Wno-error=maybe-uninitialized)
endif()
if(FRICTIONLESS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FRICTIONLESS_FUZZ)
  # coverage for libFuzzer plus the sanitizers that turn a bad read into a finding
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(slider)
add_subdirectory(granular)

# `cmake --install build --prefix DIR`: the two programs, the three libraries with their headers,
# and a CMake package: find_package(Frictionless) gives frictionless::common, ::slider, ::granular
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS slider granular RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS frictionless_common slider_model granular_engine ${GRANULAR_LAYER_TARGETS} EXPORT FrictionlessTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY common slider granular DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictionless
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT FrictionlessTargets NAMESPACE frictionless:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Frictionless)
configure_package_config_file(cmake/FrictionlessConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/FrictionlessConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Frictionless)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/FrictionlessConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/FrictionlessConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/FrictionlessConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Frictionless)

if(FRICTIONLESS_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(FRICTIONLESS_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  include(CTest)
  add_subdirectory(tests)
endif()
