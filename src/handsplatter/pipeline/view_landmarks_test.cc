// choose_subject_hand on hand-made detections: which hand each view keeps, the vote, and the
// refusal of photos of two different hands. (MediaPipe on a real picture with two hands:
// measure_test ASecondHandInAViewIsPassedOver.)
#include "handsplatter/pipeline/view_landmarks.h"

#include <gtest/gtest.h>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

// MediaPipe's label for an un-mirrored photo is the other side's (hands/hand.h).
hands::Hand hand(Handedness side, float presence, float score = 0.9f) {
  hands::Hand h;
  h.handedness.index = side == Handedness::kRight ? 0 : 1;
  h.handedness.label = side == Handedness::kRight ? "Left" : "Right";
  h.handedness.score = score;
  h.presence = presence;
  return h;
}

std::vector<std::string> names(std::size_t n) {
  std::vector<std::string> out;
  for (std::size_t v = 0; v < n; ++v) out.push_back("view_" + std::to_string(v) + ".jpg");
  return out;
}

constexpr auto R = Handedness::kRight;
constexpr auto L = Handedness::kLeft;

TEST(ChooseSubjectHand, KeepsTheSubjectsSidePassingOverASecondHand) {
  // Ten views of a right hand; in two a left hand is also in the picture, once more confident;
  // one view found nothing; one found only the left hand.
  std::vector<std::vector<hands::Hand>> d(10);
  for (int v = 0; v < 10; ++v) d[v] = {hand(R, 0.9f)};
  d[3] = {hand(L, 0.99f), hand(R, 0.8f)};
  d[4] = {hand(R, 0.9f), hand(L, 0.7f)};
  d[6] = {};
  d[8] = {hand(L, 0.95f)};
  const SubjectHand chosen = choose_subject_hand(d, std::nullopt, names(10), "photos");
  EXPECT_EQ(chosen.hand, R);
  EXPECT_EQ(chosen.detected, 8);
  EXPECT_EQ(chosen.others, 1);
  ASSERT_EQ(chosen.views.size(), 10u);
  EXPECT_FLOAT_EQ(chosen.views[3].hand.presence, 0.8f);
  EXPECT_EQ(hands::anatomical_handedness(chosen.views[3].hand.handedness), R);
  EXPECT_FALSE(chosen.views[6].found());
  EXPECT_FALSE(chosen.views[8].found());
  // Given, the side is not voted on.
  const SubjectHand given = choose_subject_hand(d, R, names(10), "photos");
  EXPECT_EQ(given.detected, 8);
}

TEST(ChooseSubjectHand, TheVoteWeighsEachViewsMostConfidentHand) {
  std::vector<std::vector<hands::Hand>> d = {{hand(L, 0.9f, 0.99f)}, {hand(L, 0.9f, 0.98f)},
                                             {hand(L, 0.9f, 0.97f)}, {hand(R, 0.5f), hand(L, 0.95f)}};
  EXPECT_EQ(choose_subject_hand(d, std::nullopt, names(4), "photos").hand, L);
}

TEST(ChooseSubjectHand, PhotosOfTwoDifferentHandsAreRefusedNamingViews) {
  std::vector<std::vector<hands::Hand>> d(12);
  for (int v = 0; v < 12; ++v) d[v] = {hand(v < 7 ? R : L, 0.9f)};
  try {
    choose_subject_hand(d, std::nullopt, names(12), "the/photos");
    FAIL() << "a folder of two hands was measured";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("two different hands: a left hand alone in 5 views (view_7.jpg, view_8.jpg, view_9.jpg, ...), a right hand in 7"),
              std::string::npos) << e.what();
    EXPECT_EQ(e.where(), "the/photos");
  }
  // A hand given as the wrong side: every view shows the other one.
  try {
    choose_subject_hand(std::vector<std::vector<hands::Hand>>(5, {hand(L, 0.9f)}), R, names(5), "p");
    FAIL() << "a left hand was measured as the right one";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("the photos show a left hand (5 views), not the right hand asked for"),
              std::string::npos) << e.what();
  }
  // Two of three views the other side's (a fist MediaPipe barely sees): under three, passed over.
  EXPECT_EQ(choose_subject_hand({{hand(R, 0.9f)}, {hand(L, 0.6f)}, {hand(L, 0.6f)}}, R, names(3), "p").others, 2);
  // Under a third of the views: passed over, not refused.
  for (int v = 0; v < 12; ++v) d[v] = {hand(v < 9 ? R : L, 0.9f)};
  EXPECT_EQ(choose_subject_hand(d, std::nullopt, names(12), "p").others, 3);
}

}  // namespace
}  // namespace hs
