add_executable(handsplatter main.cc flags.cc cmd_demo.cc cmd_measure.cc cmd_sweep.cc measure_options.cc cmd_landmarks.cc cmd_agreement.cc cmd_synth.cc cmd_inspect.cc cmd_splat.cc cmd_model_dump.cc cmd_study.cc cmd_serve.cc)
target_link_libraries(handsplatter PRIVATE hs::pipeline hs::core hs::io hs::hands hs::stats hs::synth hs::splat hs::sfm hs::study hs::report hs::server CLI11::CLI11)
target_compile_definitions(handsplatter PRIVATE HS_VERSION="${PROJECT_VERSION}" HS_TARGET_ISA="${HS_TARGET_ISA}"
  HS_WORKFLOW_DIR="${CMAKE_SOURCE_DIR}/workflow")
# The binary sits at build/handsplatter, where README.md says.
set_target_properties(handsplatter PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(HS_BUILD_TESTS AND NOT HS_FUZZ_BUILD)
  add_test(NAME cli/handsplatter COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:handsplatter>)
  set_tests_properties(cli/handsplatter PROPERTIES TIMEOUT 300)
  if(NOT HS_TSAN_BUILD)
    # The web application for real: Chromium through its pages, kill -9 faults (about 2 minutes).
    add_test(NAME cli/serve COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/serve_test.sh $<TARGET_FILE:handsplatter>)
    set_tests_properties(cli/serve PROPERTIES TIMEOUT 900 LABELS integration)
  endif()
  if(NOT HS_NATIVE AND NOT HS_TSAN_BUILD)
    add_test(NAME cli/portable COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/portable_test.sh
      $<TARGET_FILE:handsplatter> ${HS_MARCH} ${CMAKE_CXX_COMPILER})
    set_tests_properties(cli/portable PROPERTIES TIMEOUT 300)
  endif()
endif()
