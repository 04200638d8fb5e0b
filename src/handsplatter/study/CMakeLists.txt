hs_library(study
  SOURCES study.cc
  DEPS hs::stats hs::video hs::core nlohmann_json::nlohmann_json)

hs_test(layout SOURCES study_test.cc DEPS hs::study)
