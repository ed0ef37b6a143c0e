# rsc::common: what every other library and program uses. cli_checks.h is
# header-only and needs CLI11 from the program that includes it.
rsc_library(common
  SOURCES error.cpp file_io.cpp numeric_policy.cpp pose.cpp
  PUBLIC Eigen3::Eigen)
