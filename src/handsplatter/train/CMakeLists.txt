# Training data (and, later, training) for the landmark network of issue 34. Nothing in the
# pipeline links it: apps/train does.
hs_library(train
  SOURCES landmark_crops.cc
  DEPS hs::hands hs::synth hs::core opencv_imgcodecs nlohmann_json::nlohmann_json)
hs_test(landmark_crops SOURCES landmark_crops_test.cc DEPS hs::train LABEL integration)
