#include "handsplatter/pipeline/ingest.h"

#include <gtest/gtest.h>

#include <fstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"

namespace hs {
namespace {

class IngestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("hs_ingest_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_ / "photos");
    std::filesystem::create_directories(root_ / "out");
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  // Each photo its own colour (from its name), so no two are copies of each other.
  void photo(const std::string& name, int w, int h) {
    const auto shade = static_cast<double>(std::hash<std::string>{}(name) % 200);
    write_image(root_ / "photos" / name, cv::Mat(h, w, CV_8UC3, cv::Scalar(10 + shade, 20, 30)));
  }
  std::filesystem::path root_;
};

TEST_F(IngestTest, CapsSizeSkipsJunkAndNeverWritesIntoThePhotos) {
  photo("b.jpg", 400, 300);
  photo("a.png", 400, 300);
  std::ofstream(root_ / "photos" / "notes.txt") << "x";
  std::ofstream(root_ / "photos" / "broken.jpg") << "not a jpeg";
  const auto before = candidate_photos(root_ / "photos");
  const IngestedPhotos got = ingest_photos(root_ / "photos", root_ / "out", 200);
  ASSERT_EQ(got.names.size(), 2u);
  EXPECT_EQ(got.names[0], "a.png");
  EXPECT_EQ(got.names[1], "b.png");
  EXPECT_EQ(got.width, 200);
  EXPECT_EQ(got.height, 150);
  EXPECT_DOUBLE_EQ(got.scale, 0.5);
  EXPECT_EQ(got.skipped.size(), 2u);
  EXPECT_EQ(read_image_rgb(root_ / "out" / "b.png").cols, 200);
  EXPECT_EQ(candidate_photos(root_ / "photos"), before);
}

TEST_F(IngestTest, ACopiedPhotoIsSkippedNamingTheOriginal) {
  photo("a.png", 400, 300);
  photo("c.png", 400, 300);
  std::filesystem::copy_file(root_ / "photos" / "a.png", root_ / "photos" / "b.png");
  const IngestedPhotos got = ingest_photos(root_ / "photos", root_ / "out", 400);
  EXPECT_EQ(got.names, (std::vector<std::string>{"a.png", "c.png"}));
  ASSERT_EQ(got.skipped.size(), 1u);
  EXPECT_NE(got.skipped[0].find("b.png: the same photo as a.png"), std::string::npos) << got.skipped[0];
  EXPECT_FALSE(std::filesystem::exists(root_ / "out" / "b.png"));
}

TEST_F(IngestTest, ClearErrors) {
  EXPECT_THROW(ingest_photos(root_ / "photos", root_ / "out", 200), Error);  // empty
  EXPECT_THROW(ingest_photos(root_ / "nowhere", root_ / "out", 200), Error);
  photo("a.png", 400, 300);
  photo("b.png", 300, 400);
  EXPECT_THROW(ingest_photos(root_ / "photos", root_ / "out", 1000), Error);  // mixed sizes
  std::filesystem::remove(root_ / "photos" / "b.png");
  photo("a.jpg", 400, 300);
  EXPECT_THROW(ingest_photos(root_ / "photos", root_ / "out", 1000), Error);  // a.png + a.jpg
}

TEST_F(IngestTest, HeicPhotosAreNamedWithWhatToDo) {
  std::ofstream(root_ / "photos" / "IMG_0001.HEIC") << "....ftypheic";
  try {
    ingest_photos(root_ / "photos", root_ / "out", 200);
    FAIL() << "HEIC only";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("1 are HEIC/HEIF, HEIC/HEIF photos cannot be read: export them as JPEG"),
              std::string::npos)
        << e.what_part();
  }
  photo("a.jpg", 400, 300);
  const IngestedPhotos got = ingest_photos(root_ / "photos", root_ / "out", 200);
  ASSERT_EQ(got.skipped.size(), 1u);
  EXPECT_NE(got.skipped[0].find("export them as JPEG"), std::string::npos);
}

TEST_F(IngestTest, TruncatedJpegAmongGoodPhotosIsSkippedAndPathsMayHaveSpacesAndAccents) {
  const auto photos = root_ / "Patient Zoë 1" / "fotos ñ";
  std::filesystem::create_directories(photos);
  cv::Mat gradient(300, 400, CV_8UC3);
  for (int r = 0; r < gradient.rows; ++r) {
    for (int c = 0; c < gradient.cols; ++c) gradient.at<cv::Vec3b>(r, c) = cv::Vec3b(r % 256, c % 256, 90);
  }
  write_image(photos / "a.jpg", gradient);
  write_image(photos / "b.jpg", 255 - gradient);
  std::string bytes;
  {
    std::ifstream in(photos / "b.jpg", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(photos / "c.jpg", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  std::filesystem::create_directories(root_ / "out ü");
  const IngestedPhotos got = ingest_photos(photos, root_ / "out ü", 400);
  EXPECT_EQ(got.names, (std::vector<std::string>{"a.png", "b.png"}));
  ASSERT_EQ(got.skipped.size(), 1u);
  EXPECT_NE(got.skipped[0].find("c.jpg"), std::string::npos);
}

}  // namespace
}  // namespace hs
