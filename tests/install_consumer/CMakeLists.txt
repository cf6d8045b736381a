# A project outside the repository that uses the installed package (tests/check_install.cmake).
cmake_minimum_required(VERSION 3.20)
project(FrictionlessConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Frictionless 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE frictionless::granular frictionless::slider frictionless::common)
