hs_library(goniometry SOURCES angles.cc hand_model.cc DEPS hs::core)
hs_test(angles SOURCES angles_test.cc DEPS hs::goniometry nlohmann_json::nlohmann_json)
