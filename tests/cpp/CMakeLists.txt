find_package(Catch2 2 REQUIRED)
add_executable(flexgait_tests
  main.cpp
  test_parameters.cpp
  test_kinematics.cpp
  test_dynamics.cpp
  test_contact.cpp
  test_jacobian.cpp
  test_errors.cpp
  test_integrators.cpp
  test_gait.cpp
  test_floquet.cpp
  test_rules.cpp
  test_intermittent.cpp
  test_validation.cpp
  test_speed_equivalence.cpp
  test_cvode_kernels.cpp
  test_sampled.cpp
  test_interrupt.cpp
)
target_link_libraries(flexgait_tests PRIVATE flexgait::flexgait Catch2::Catch2)
target_compile_definitions(flexgait_tests PRIVATE FLEXGAIT_DESIGNED_GAIT="${PROJECT_SOURCE_DIR}/python/flexgait/gaits/designed.json")
# One CTest entry per TEST_CASE (Catch2's own discovery, after each build), so that `ctest -j` spreads the cases over
# the cores; a name must not contain ';' (CMake's list separator).
include(Catch)
catch_discover_tests(flexgait_tests)
