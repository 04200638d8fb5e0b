hs_library(core
  SOURCES assets.cc camera.cc error.cc file_util.cc image.cc log.cc numeric.cc parallel.cc progress.cc
    rigid3.cc subprocess.cc
  DEPS Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
target_compile_definitions(hs_core PRIVATE HS_DEFAULT_ASSET_DIR="${HS_DEFAULT_ASSET_DIR}")

hs_test(rigid3 SOURCES rigid3_test.cc DEPS hs::core)
hs_test(camera SOURCES camera_test.cc DEPS hs::core)
hs_test(image SOURCES image_test.cc DEPS hs::core)
hs_test(util SOURCES parallel_test.cc file_util_test.cc subprocess_test.cc numeric_test.cc DEPS hs::core TSAN)
hs_fuzzer(jpeg_complete SOURCES jpeg_complete_fuzz.cc DEPS hs::core
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz/jpeg)
