# components/navigation: the paper's potential field (section 3) with the operator's orders.
# The library is pure (Eigen); node/ is the thin DDS side (saviour-navigation).

saviour_library(saviour_navigation
  SRCS src/coverage_grid.cc src/navigator.cc src/potential_field.cc src/safety.cc
  PUBLIC_DEPS Eigen3::Eigen)

saviour_test(navigation_unit_test
  SRCS src/coverage_grid_test.cc src/navigator_test.cc src/potential_field_test.cc
       src/safety_test.cc
  DEPS saviour_navigation)
