# Finds surfctl's system dependencies (all from Debian bookworm) and wraps each in
# an imported target. Used by our own build and by the installed surfctlConfig.cmake,
# so a C++ consumer finds exactly what we were built against.
#
# A missing dependency stops configuration with the Debian package that provides it;
# `scripts/install-system-deps.sh` installs them all.

macro(_surfctl_missing what package)
  message(FATAL_ERROR
    "surfctl: ${what} was not found. Install the Debian package '${package}' "
    "(sudo apt-get install ${package}), or run scripts/install-system-deps.sh.")
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  _surfctl_missing("Eigen3" "libeigen3-dev")
endif()

if(NOT TARGET surfctl::kdl)
  # Debian's orocos_kdl config only sets variables; make a proper target from them.
  find_package(orocos_kdl QUIET)
  find_library(SURFCTL_KDL_LIBRARY NAMES orocos-kdl)
  find_path(SURFCTL_KDL_INCLUDE_DIR NAMES kdl/chain.hpp)
  if(NOT orocos_kdl_FOUND OR NOT SURFCTL_KDL_LIBRARY OR NOT SURFCTL_KDL_INCLUDE_DIR)
    _surfctl_missing("Orocos KDL" "liborocos-kdl-dev")
  endif()
  add_library(surfctl::kdl INTERFACE IMPORTED)
  set_target_properties(surfctl::kdl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SURFCTL_KDL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SURFCTL_KDL_LIBRARY};Eigen3::Eigen")
endif()

if(NOT TARGET surfctl::urdfdom)
  # Deliberately NOT kdl_parser (see docs/design.md §1): urdfdom only.
  find_package(urdfdom QUIET)
  if(NOT urdfdom_FOUND OR NOT TARGET urdfdom::urdfdom_model)
    _surfctl_missing("urdfdom" "liburdfdom-dev")
  endif()
  add_library(surfctl::urdfdom INTERFACE IMPORTED)
  set_target_properties(surfctl::urdfdom PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${urdfdom_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "urdfdom::urdfdom_model")
endif()

if(NOT TARGET surfctl::ode)
  find_package(PkgConfig QUIET)
  if(NOT PKG_CONFIG_FOUND)
    _surfctl_missing("pkg-config (needed to find ODE)" "pkg-config")
  endif()
  pkg_check_modules(SURFCTL_ODE QUIET IMPORTED_TARGET ode)
  if(NOT SURFCTL_ODE_FOUND)
    _surfctl_missing("ODE (Open Dynamics Engine)" "libode-dev")
  endif()
  add_library(surfctl::ode INTERFACE IMPORTED)
  set_target_properties(surfctl::ode PROPERTIES
    INTERFACE_LINK_LIBRARIES "PkgConfig::SURFCTL_ODE")
endif()

if(NOT TARGET surfctl::tomlplusplus)
  # toml++ reads the scenario files (cpp/src/scenario). Used header-only: the Debian
  # package's config would link its shared library, which the Python extension module
  # then needs at run time; the header-only form needs nothing but the headers.
  find_path(SURFCTL_TOMLPLUSPLUS_INCLUDE_DIR NAMES toml++/toml.h)
  if(NOT SURFCTL_TOMLPLUSPLUS_INCLUDE_DIR)
    _surfctl_missing("toml++ (tomlplusplus) 3" "libtomlplusplus-dev")
  endif()
  file(STRINGS "${SURFCTL_TOMLPLUSPLUS_INCLUDE_DIR}/toml++/impl/version.h" _surfctl_toml_major
       REGEX "#define TOML_LIB_MAJOR")
  if(NOT _surfctl_toml_major MATCHES "TOML_LIB_MAJOR[ \t]+3")
    _surfctl_missing("toml++ 3.x (found another major version)" "libtomlplusplus-dev")
  endif()
  add_library(surfctl::tomlplusplus INTERFACE IMPORTED)
  set_target_properties(surfctl::tomlplusplus PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SURFCTL_TOMLPLUSPLUS_INCLUDE_DIR}")
endif()

if(NOT TARGET surfctl::assimp)
  # assimp reads the URDF collision meshes (STL, OBJ, DAE; cpp/src/geometry/triangle_mesh.cpp).
  find_package(assimp 5 QUIET CONFIG)
  if(NOT TARGET assimp::assimp)
    _surfctl_missing("assimp 5 (Open Asset Import Library)" "libassimp-dev")
  endif()
  add_library(surfctl::assimp INTERFACE IMPORTED)
  set_target_properties(surfctl::assimp PROPERTIES
    INTERFACE_LINK_LIBRARIES "assimp::assimp")
endif()
