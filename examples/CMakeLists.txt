# Examples build against the in-tree target here; examples/installed/ shows (and CI
# checks) the same code built against an installed surfctl via find_package.
file(GLOB SURFCTL_EXAMPLE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src ${SURFCTL_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE surfctl::surfctl)
  target_compile_definitions(example_${name} PRIVATE SURFCTL_DATA_DIR="${PROJECT_SOURCE_DIR}/python/surfctl/data")
endforeach()
