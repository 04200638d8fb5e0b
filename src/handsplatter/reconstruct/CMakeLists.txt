find_package(Ceres REQUIRED)
hs_library(reconstruct
  SOURCES capture_spread.cc carve.cc finger_fit.cc hill_climb.cc posed_camera.cc triangulate.cc
  DEPS hs::core Ceres::ceres)
hs_test(capture_spread SOURCES capture_spread_test.cc DEPS hs::reconstruct)
hs_test(carve SOURCES carve_test.cc DEPS hs::reconstruct)
hs_test(triangulate SOURCES triangulate_test.cc DEPS hs::reconstruct)
hs_test(hill_climb SOURCES hill_climb_test.cc DEPS hs::reconstruct)
hs_test(finger_fit SOURCES finger_fit_test.cc DEPS hs::reconstruct)
