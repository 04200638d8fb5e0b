hs_library(stats
  SOURCES distributions.cc limits_of_agreement.cc repeated_measures.cc icc.cc regression.cc
          accuracy.cc csv.cc angle_table.cc agreement.cc agreement_output.cc bland_altman_plot.cc
          interval_coverage.cc
  DEPS hs::core nlohmann_json::nlohmann_json)
# Boost.Math is header-only; its headers stay inside distributions.cc.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(hs_stats PRIVATE Boost::headers)

hs_test(statistics
  SOURCES limits_of_agreement_test.cc repeated_measures_test.cc icc_test.cc regression_test.cc
          accuracy_test.cc distributions_test.cc
  DEPS hs::stats)
hs_test(tables
  SOURCES csv_test.cc angle_table_test.cc agreement_test.cc agreement_output_test.cc
          bland_altman_plot_test.cc interval_coverage_test.cc
  DEPS hs::stats)
# The seeds (testdata/fuzz_angle_table) are also read by angle_table_test.
hs_fuzzer(angle_table SOURCES angle_table_fuzz.cc DEPS hs::stats
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/testdata/fuzz_angle_table)
