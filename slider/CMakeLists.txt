add_library(slider_model STATIC profile.cpp impact.cpp rigid_slider.cpp soft_slider.cpp slider_run.cpp sweep.cpp)
target_include_directories(slider_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(slider_model PUBLIC frictionless_common)

add_executable(slider main.cpp cli_options.cpp report.cpp)
target_link_libraries(slider PRIVATE slider_model CLI11::CLI11)
