# One GoogleTest executable per test_*.cpp file, each registered with ctest.
# Every executable links the allocation counter (alloc_counter.cpp), which
# interposes malloc/free so tests can prove that a call allocates nothing.
find_package(GTest REQUIRED)
if(NOT TARGET GTest::gtest_main)
  message(FATAL_ERROR "surfctl: GoogleTest not found. Install the Debian package 'libgtest-dev'.")
endif()

add_library(surfctl_test_support STATIC alloc_counter.cpp test_support.cpp)
target_link_libraries(surfctl_test_support PUBLIC surfctl::surfctl GTest::gtest)
target_include_directories(surfctl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(surfctl_test_support PUBLIC
  SURFCTL_DATA_DIR="${PROJECT_SOURCE_DIR}/python/surfctl/data"
  SURFCTL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  $<$<BOOL:${SURFCTL_SANITIZE}>:SURFCTL_SANITIZE=1>)

file(GLOB_RECURSE SURFCTL_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
list(REMOVE_ITEM SURFCTL_TEST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp")
foreach(src ${SURFCTL_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # Tests may use KDL/ODE directly as independent oracles.
  target_link_libraries(${name} PRIVATE surfctl_test_support GTest::gtest_main surfctl::kdl surfctl::urdfdom surfctl::ode)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES TIMEOUT 900)
endforeach()

# The digest of the paper run's log, printed (scripts/paper-log-digest.sh); test_golden_digest compares it.
add_executable(paper_log_digest tools/paper_log_digest.cpp)
target_link_libraries(paper_log_digest PRIVATE surfctl::surfctl)
target_compile_definitions(paper_log_digest PRIVATE SURFCTL_DATA_DIR="${PROJECT_SOURCE_DIR}/python/surfctl/data")
