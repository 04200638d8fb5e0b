hs_library(pipeline
  SOURCES angle_rows.cc ingest.cc joint_estimation.cc joint_inputs.cc measure.cc registered_views.cc
    report_figures.cc view_landmarks.cc workspace.cc
  DEPS hs::report hs::video hs::hands hs::handfit hs::reconstruct hs::segment hs::sfm hs::splat hs::io hs::stats hs::goniometry hs::core nlohmann_json::nlohmann_json)
hs_test(joint_estimation SOURCES joint_estimation_test.cc DEPS hs::pipeline)
hs_test(view_landmarks SOURCES view_landmarks_test.cc DEPS hs::pipeline)
hs_test(measure SOURCES measure_test.cc DEPS hs::pipeline hs::synth hs::stats TIMEOUT 900 LABEL integration)
hs_test(measure_video SOURCES measure_video_test.cc DEPS hs::pipeline hs::synth hs::stats TIMEOUT 900 LABEL integration)
hs_test(ingest SOURCES ingest_test.cc DEPS hs::pipeline)
hs_test(workspace SOURCES workspace_test.cc DEPS hs::pipeline)
hs_test(measure_keys SOURCES measure_keys_test.cc DEPS hs::pipeline)
