# Unit tests (label unit): laws, geometry, parameters.
add_executable(cfm_unit_tests
  laws/cfm_law_test.cc
  laws/micro_parameters_test.cc)
target_link_libraries(cfm_unit_tests PRIVATE cfm_core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(cfm_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
