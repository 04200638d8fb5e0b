find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(exiv2 REQUIRED)

hs_library(synth
  SOURCES hand_asset.cc rig.cc pose.cc subdivision.cc noise.cc scene.cc forearm.cc materials.cc renderer.cc
          capture.cc anatomy.cc realism.cc photo_file.cc json_object.cc sweep.cc ray_mesh.cc
  DEPS hs::core hs::io hs::goniometry TinyGLTF::TinyGLTF embree exiv2lib nlohmann_json::nlohmann_json)

hs_test(synth SOURCES rig_test.cc subdivision_test.cc pose_test.cc capture_test.cc anatomy_test.cc
                     realism_test.cc sweep_test.cc ray_mesh_test.cc DEPS hs::synth)
hs_fuzzer(pose SOURCES pose_fuzz.cc DEPS hs::synth SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz/pose)
hs_fuzzer(anatomy SOURCES anatomy_fuzz.cc DEPS hs::synth SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz/anatomy)
hs_fuzzer(landmarks2d SOURCES landmarks2d_fuzz.cc DEPS hs::synth SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz/landmarks2d)
