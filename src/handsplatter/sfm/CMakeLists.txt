hs_library(sfm SOURCES colmap_runner.cc pose_error.cc DEPS hs::io)
hs_test(pose_error SOURCES pose_error_test.cc DEPS hs::sfm)
hs_test(colmap_runner SOURCES colmap_runner_test.cc DEPS hs::sfm hs::synth TIMEOUT 900 LABEL integration)
