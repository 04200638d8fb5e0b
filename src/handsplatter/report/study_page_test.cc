#include "handsplatter/report/study_page.h"

#include <gtest/gtest.h>

namespace hs {
namespace {

TEST(StudyPage, SaysWhenEveryReadingWasLeftOutByItsVerdict) {
  StudyPage page;
  page.reference = "gonio.csv";
  page.include = "ok";
  page.left_out = 12;
  std::string html = study_page_html(page);
  EXPECT_NE(html.find("Nothing to compare: all 12 readings that match a joint of gonio.csv have a "
                      "verdict outside ok"),
            std::string::npos);
  EXPECT_NE(html.find("--include ok,wide"), std::string::npos);
  page.left_out = 0;
  html = study_page_html(page);
  EXPECT_NE(html.find("No joint of gonio.csv matches a measured joint."), std::string::npos);
}

}  // namespace
}  // namespace hs
