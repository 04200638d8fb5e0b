hs_library(video
  SOURCES video_file.cc blur.cc frames.cc
  DEPS hs::hands hs::core opencv_core opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json)

hs_test(frames SOURCES video_test.cc DEPS hs::video hs::synth LABEL integration)
