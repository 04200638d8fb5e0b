hs_library(io
  SOURCES byte_reader.cc text_reader.cc
          colmap_model.cc colmap_model_binary.cc colmap_model_text.cc synthetic_colmap.cc
          ply_format.cc ply_vertices.cc splat_ply.cc point_ply.cc mesh_ply.cc
          transforms_json.cc
  DEPS hs::core nlohmann_json::nlohmann_json)

hs_test(colmap_model SOURCES colmap_model_test.cc DEPS hs::io)
hs_test(splat_ply SOURCES splat_ply_test.cc DEPS hs::io)
hs_test(mesh_ply SOURCES mesh_ply_test.cc DEPS hs::io)
hs_test(point_ply SOURCES point_ply_test.cc DEPS hs::io)
hs_test(transforms_json SOURCES transforms_json_test.cc DEPS hs::io)

# One libFuzzer target per parser, seeded from testdata/fuzz/<name>.
foreach(fuzzer colmap_binary colmap_text ply transforms_json)
  hs_fuzzer(${fuzzer} SOURCES fuzz/${fuzzer}_fuzz.cc DEPS hs::io
    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz/${fuzzer})
endforeach()
