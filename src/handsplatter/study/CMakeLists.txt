hs_library(study
  SOURCES study.cc
  DEPS hs::stats hs::video hs::goniometry hs::core nlohmann_json::nlohmann_json)

hs_test(layout SOURCES study_test.cc DEPS hs::study)
# Runs the real snakemake and build/handsplatter on three small hands (about 3 minutes).
hs_test(workflow SOURCES workflow_test.cc DEPS hs::study hs::synth TIMEOUT 900 LABEL integration)
