cmake_minimum_required(VERSION 3.16)
project(surfctl VERSION 0.1.0 LANGUAGES C CXX)

# Options in the style of Ruckig: everything a C++ user does not need is opt-in
# from the Python build, and the tests/examples are on for a plain checkout.
option(SURFCTL_BUILD_TESTS "Build the GoogleTest unit tests (ctest)" ON)
option(SURFCTL_BUILD_PYTHON "Build the pybind11 extension surfctl._core" OFF)
option(SURFCTL_BUILD_BENCHMARKS "Build the Google Benchmark binaries in bench/" OFF)
option(SURFCTL_BUILD_EXAMPLES "Build the C++ examples in examples/" ON)
option(SURFCTL_WARNINGS_AS_ERRORS "Treat compiler warnings in our code as errors" OFF)
option(SURFCTL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(SURFCTL_BUILD_PYTHON)
  # The core library is linked statically into the extension module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SurfctlDependencies)   # Eigen3, KDL, urdfdom, ODE, toml++, assimp, with Debian package hints

if(SURFCTL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------- the library
file(GLOB_RECURSE SURFCTL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp")
add_library(surfctl STATIC ${SURFCTL_SOURCES})
add_library(surfctl::surfctl ALIAS surfctl)
target_compile_features(surfctl PUBLIC cxx_std_17)
target_include_directories(surfctl
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
    $<INSTALL_INTERFACE:include>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src)
target_link_libraries(surfctl
  PUBLIC Eigen3::Eigen
  PRIVATE surfctl::kdl surfctl::urdfdom surfctl::ode surfctl::tomlplusplus surfctl::assimp)
target_compile_options(surfctl PRIVATE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SURFCTL_WARNINGS_AS_ERRORS}>:-Werror>)
set_target_properties(surfctl PROPERTIES EXPORT_NAME surfctl)

# ---------------------------------------------------------------- install + package
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Where dataDirectory() (scenario_reader.hpp) looks for pa10.urdf and the scenarios: the
# source tree (a build tree's data) and where `install` below puts python/surfctl/data.
# On that one source only, so another install prefix recompiles one file.
set_property(SOURCE cpp/src/scenario/scenario_reader.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  SURFCTL_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python/surfctl/data"
  SURFCTL_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/surfctl")
if(NOT SURFCTL_BUILD_PYTHON)
  install(TARGETS surfctl EXPORT surfctlTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY cpp/include/surfctl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT surfctlTargets NAMESPACE surfctl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surfctl)
  configure_package_config_file(cmake/surfctlConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/surfctlConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surfctl
    PATH_VARS CMAKE_INSTALL_DATADIR)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/surfctlConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES
    ${CMAKE_CURRENT_BINARY_DIR}/surfctlConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/surfctlConfigVersion.cmake
    cmake/SurfctlDependencies.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surfctl)
  install(DIRECTORY python/surfctl/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/surfctl)
endif()

# ---------------------------------------------------------------- tests
if(SURFCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(SURFCTL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SURFCTL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------- Python
if(SURFCTL_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB SURFCTL_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings/*.cpp")
  pybind11_add_module(_core MODULE ${SURFCTL_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE surfctl::surfctl)
  target_compile_definitions(_core PRIVATE SURFCTL_VERSION="${PROJECT_VERSION}")
  install(TARGETS _core LIBRARY DESTINATION surfctl)
endif()
