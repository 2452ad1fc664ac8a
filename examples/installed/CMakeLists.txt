# Builds the C++ examples against an INSTALLED surfctl, the way another program
# embeds it:  cmake -S examples/installed -B build-ex -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.16)
project(surfctl_installed_examples LANGUAGES C CXX)
find_package(surfctl 0.1 REQUIRED)
file(GLOB EXAMPLES "${CMAKE_CURRENT_SOURCE_DIR}/../*.cpp")
foreach(src ${EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE surfctl::surfctl)
  target_compile_definitions(${name} PRIVATE SURFCTL_DATA_DIR="${surfctl_DATA_DIR}")
endforeach()
