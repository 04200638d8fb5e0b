find_package(Ceres REQUIRED)
hs_library(handfit
  SOURCES hand_fit.cc hand_model.cc shared_error.cc silhouette.cc
  DEPS hs::reconstruct hs::goniometry hs::core Ceres::ceres opencv_imgproc)
hs_test(hand_model SOURCES hand_model_test.cc DEPS hs::handfit)
hs_test(hand_fit SOURCES hand_fit_test.cc DEPS hs::handfit)
hs_test(shared_error SOURCES shared_error_test.cc DEPS hs::handfit)
