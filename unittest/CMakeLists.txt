find_package(GTest REQUIRED)
include(GoogleTest)

# pure physics: links the kernels and GoogleTest only, no LAMMPS
add_executable(test_collision
  collision/test_restitution.cpp
  collision/test_stereo_impact.cpp
  collision/test_contact_solver.cpp)
target_link_libraries(test_collision PRIVATE wetlb_kernels GTest::gtest_main)
gtest_discover_tests(test_collision TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)
