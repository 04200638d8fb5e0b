hs_library(nn
  SOURCES flatbuffer.cc model.cc model_data.cc memory_plan.cc interpreter.cc worker_pool.cc
    ops/activation.cc ops/add.cc ops/broadcast.cc ops/concatenation.cc ops/conv_2d.cc
    ops/depthwise_conv_2d.cc ops/dequantize.cc ops/fully_connected.cc ops/logistic.cc
    ops/max_pool_2d.cc ops/mean.cc ops/pad.cc ops/prelu.cc ops/registry.cc ops/reshape.cc
    ops/resize_bilinear.cc ops/window.cc
  DEPS hs::core Eigen3::Eigen)
# Each op keeps its prepare() and eval() in its own file's anonymous namespace (the registry
# takes them by address): the ops stay out of the unity build's batches.
file(GLOB hs_nn_ops CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ops/*.cc)
set_source_files_properties(${hs_nn_ops} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# Test helpers: an in-memory .tflite writer and naive reference ops (also used by the fuzzer's corpus).
hs_library(nn_testing
  SOURCES testing/corpus.cc testing/flatbuffer_writer.cc testing/model_builder.cc testing/reference_interpreter.cc
    testing/reference_ops.cc
  DEPS hs::nn)

hs_test(ops SOURCES ops_test.cc DEPS hs::nn_testing TSAN)
hs_test(models SOURCES model_test.cc DEPS hs::nn_testing nlohmann_json::nlohmann_json TSAN)
hs_test(reader SOURCES reader_test.cc DEPS hs::nn_testing)
# The seeds (fuzz_corpus/) are also checked by reader_test.
hs_fuzzer(model SOURCES model_fuzz.cc DEPS hs::nn SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus)
hs_test(worker_pool SOURCES worker_pool_test.cc DEPS hs::nn TSAN)
