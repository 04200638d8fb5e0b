# One library per module folder, tests beside the code (see docs/ARCHITECTURE.md).
#
#   hs_library(core SOURCES a.cc b.cc DEPS Eigen3::Eigen)      -> target hs_core, alias hs::core
#   hs_test(core SOURCES a_test.cc DEPS hs::core)               -> ctest name core/<first test file stem>
#   hs_fuzzer(ply SOURCES ply_fuzz.cc DEPS hs::io SEEDS dir)   -> only in a clang HS_FUZZ_BUILD tree
function(hs_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(hs_${name} STATIC ${ARG_SOURCES})
  add_library(hs::${name} ALIAS hs_${name})
  target_include_directories(hs_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(hs_${name} PUBLIC ${ARG_DEPS})
endfunction()

function(hs_test name)
  if(NOT HS_BUILD_TESTS OR HS_FUZZ_BUILD)
    return()
  endif()
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  get_filename_component(module ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(target test_${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    HS_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    HS_TEST_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    HS_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${module}/${name} COMMAND ${target})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${module}/${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  if(ARG_LABEL)
    set_tests_properties(${module}/${name} PROPERTIES LABELS ${ARG_LABEL})
  endif()
endfunction()

# A libFuzzer target per parser, and a short run of it in ctest (so it keeps building and working).
function(hs_fuzzer name)
  if(NOT HS_FUZZ_BUILD)
    return()
  endif()
  cmake_parse_arguments(ARG "" "SEEDS" "SOURCES;DEPS" ${ARGN})
  get_filename_component(module ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(target fuzz_${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(hs_fuzzers ${target})
  # libFuzzer adds what it finds to its first corpus folder: a scratch one in the build tree,
  # the committed seeds second.
  set(corpus_args)
  if(ARG_SEEDS)
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus_${name})
    file(MAKE_DIRECTORY ${scratch})
    set(corpus_args ${scratch} ${ARG_SEEDS})
  endif()
  add_test(NAME ${module}/fuzz_${name}
    COMMAND ${target} -max_total_time=15 -rss_limit_mb=2048 -seed=1 ${corpus_args})
  set_tests_properties(${module}/fuzz_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
endfunction()
