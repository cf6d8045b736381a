add_library(slider_model STATIC profile.cpp impact.cpp rigid_slider.cpp soft_slider.cpp slider_run.cpp sweep.cpp)
target_include_directories(slider_model PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/frictionless>)
set_target_properties(slider_model PROPERTIES EXPORT_NAME slider)
add_library(frictionless::slider ALIAS slider_model)
target_link_libraries(slider_model PUBLIC frictionless_common)

add_executable(slider main.cpp cli_options.cpp report.cpp)
target_link_libraries(slider PRIVATE slider_model CLI11::CLI11)
