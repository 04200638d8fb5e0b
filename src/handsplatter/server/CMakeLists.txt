hs_library(server
  SOURCES database.cc credentials.cc store.cc uploads.cc data_folder.cc queue.cc trend.cc app.cc serve.cc
  DEPS hs::report hs::video hs::stats hs::goniometry hs::core nlohmann_json::nlohmann_json
       PkgConfig::HsSqlite PkgConfig::HsSodium PkgConfig::HsHttplib)

hs_test(database SOURCES database_test.cc DEPS hs::server)
hs_test(app SOURCES app_test.cc DEPS hs::server opencv_imgcodecs opencv_imgproc)
hs_fuzzer(app SOURCES app_fuzz.cc DEPS hs::server SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz/app)
hs_test(concurrency SOURCES concurrency_test.cc DEPS hs::server opencv_imgcodecs TSAN)
