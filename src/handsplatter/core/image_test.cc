#include "handsplatter/core/image.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

class ImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hs_image_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

cv::Mat gradient_rgb(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) image.at<cv::Vec3b>(r, c) = {uchar(c * 10), uchar(r * 20), 7};
  return image;
}

TEST_F(ImageTest, PngRoundTripKeepsRgbOrder) {
  const cv::Mat image = gradient_rgb(8, 6);
  write_image(dir_ / "a.png", image);
  const cv::Mat back = read_image_rgb(dir_ / "a.png");
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

TEST_F(ImageTest, SixteenBitGreyAndRgbaAreConverted) {
  cv::Mat grey16(4, 5, CV_16UC1, cv::Scalar(65535));
  cv::imwrite((dir_ / "g16.png").string(), grey16);
  const cv::Mat a = read_image_rgb(dir_ / "g16.png");
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(a.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));

  cv::Mat bgra(3, 3, CV_8UC4, cv::Scalar(10, 20, 30, 0));  // B, G, R, A on disk
  cv::imwrite((dir_ / "rgba.png").string(), bgra);
  const cv::Mat b = read_image_rgb(dir_ / "rgba.png");
  ASSERT_EQ(b.type(), CV_8UC3);
  EXPECT_EQ(b.at<cv::Vec3b>(1, 1), cv::Vec3b(30, 20, 10));
}

// A JPEG whose EXIF says "rotate 90° clockwise to display" (orientation 6).
std::string jpeg_with_orientation_6(const cv::Mat& bgr) {
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 100});
  // APP1 Exif segment: big-endian TIFF header, one IFD entry 0x0112 (Orientation) SHORT = 6.
  const unsigned char app1[] = {0xFF, 0xE1, 0x00, 0x22, 'E', 'x', 'i', 'f', 0, 0,
                                'M',  'M',  0x00, 0x2A, 0, 0, 0, 8,  // TIFF header, IFD at 8
                                0x00, 0x01,                            // one entry
                                0x01, 0x12, 0x00, 0x03, 0, 0, 0, 1, 0x00, 0x06, 0, 0,
                                0, 0, 0, 0};                           // no next IFD
  std::string out(reinterpret_cast<const char*>(jpeg.data()), 2);  // SOI
  out.append(reinterpret_cast<const char*>(app1), sizeof(app1));
  out.append(reinterpret_cast<const char*>(jpeg.data()) + 2, jpeg.size() - 2);
  return out;
}

// A CMYK JPEG (print workflows, some scanners) made by ImageMagick from the reference PNG: read
// as RGB, colours within JPEG's and the colour conversion's error.
TEST_F(ImageTest, CmykJpegIsReadAsRgb) {
  const std::filesystem::path data = std::filesystem::path(HS_TEST_SOURCE_DIR) / "src/handsplatter/core/testdata";
  const cv::Mat cmyk = read_image_rgb(data / "cmyk_64x48.jpg");
  const cv::Mat reference = read_image_rgb(data / "cmyk_64x48_reference.png");
  ASSERT_EQ(cmyk.type(), CV_8UC3);
  ASSERT_EQ(cmyk.size(), reference.size());
  cv::Mat difference;
  cv::absdiff(cmyk, reference, difference);
  EXPECT_LT(cv::mean(difference.reshape(1))[0], 6.0);
  // Not mistaken for an inverted (Adobe) CMYK: the red corner stays red.
  EXPECT_GT(cmyk.at<cv::Vec3b>(0, 0)[0], 200);
  EXPECT_LT(cmyk.at<cv::Vec3b>(0, 0)[2], 60);
}

// A very large photo (a 108-megapixel phone) is read whole; ingest then caps it.
TEST_F(ImageTest, A12000By9000PhotoIsRead) {
  cv::Mat big(9000, 12000, CV_8UC3, cv::Scalar(40, 80, 120));
  big(cv::Rect(3000, 2000, 4000, 3000)).setTo(cv::Scalar(200, 10, 10));
  write_image(dir_ / "big.jpg", big);
  const cv::Mat back = read_image_rgb(dir_ / "big.jpg");
  EXPECT_EQ(back.cols, 12000);
  EXPECT_EQ(back.rows, 9000);
  EXPECT_LT(cv::norm(back.at<cv::Vec3b>(4000, 5000), cv::Vec3b(200, 10, 10), cv::NORM_INF), 8.0);
}

TEST_F(ImageTest, ExifOrientationIsHonoured) {
  cv::Mat bgr(20, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr(cv::Rect(0, 0, 10, 20)).setTo(cv::Scalar(255, 255, 255));  // white band on the left
  const std::string data = jpeg_with_orientation_6(bgr);
  std::ofstream(dir_ / "rotated.jpg", std::ios::binary) << data;
  const cv::Mat image = read_image_rgb(dir_ / "rotated.jpg");
  ASSERT_EQ(image.cols, 20);  // displayed upright: portrait
  ASSERT_EQ(image.rows, 40);
  // Rotating clockwise carries the left band to the top.
  EXPECT_GT(image.at<cv::Vec3b>(2, 10)[0], 200);
  EXPECT_LT(image.at<cv::Vec3b>(37, 10)[0], 50);
}

TEST_F(ImageTest, BadFilesGiveClearErrors) {
  auto message_for = [](const std::filesystem::path& p) -> std::string {
    try {
      read_image_rgb(p);
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), p.string());
      return e.what_part();
    }
    ADD_FAILURE() << "no error for " << p;
    return {};
  };
  EXPECT_EQ(message_for(dir_ / "missing.png"), "image file not found");
  std::ofstream(dir_ / "empty.png");
  EXPECT_EQ(message_for(dir_ / "empty.png"), "image file is empty");
  std::ofstream(dir_ / "text.png") << "this is not a picture at all";
  EXPECT_NE(message_for(dir_ / "text.png").find("image"), std::string::npos);

  write_image(dir_ / "whole.png", gradient_rgb(64, 64));
  std::string bytes;
  {
    std::ifstream in(dir_ / "whole.png", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir_ / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(message_for(dir_ / "cut.png"), "cannot decode image (corrupt or truncated file)");

  // libjpeg decodes a cut JPEG without complaint (grey below the cut): the marker check refuses it.
  write_image(dir_ / "whole.jpg", gradient_rgb(64, 64));
  {
    std::ifstream in(dir_ / "whole.jpg", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_TRUE(jpeg_is_complete(bytes));
  EXPECT_EQ(read_image_rgb(dir_ / "whole.jpg").cols, 64);
  for (const std::size_t keep : {bytes.size() - 2, bytes.size() * 2 / 3, std::size_t{300}, std::size_t{3}}) {
    EXPECT_FALSE(jpeg_is_complete(std::string_view(bytes).substr(0, keep))) << keep;
  }
  std::ofstream(dir_ / "cut.jpg", std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  EXPECT_EQ(message_for(dir_ / "cut.jpg"), "truncated JPEG: the file ends before the image does (copy it again)");
  // Data after the image (a phone's appended motion-photo video) does not make it incomplete.
  EXPECT_TRUE(jpeg_is_complete(bytes + std::string(1000, '\x42')));
  EXPECT_TRUE(jpeg_is_complete("not a jpeg"));
}

TEST_F(ImageTest, MaskIsBinary) {
  cv::Mat grey(2, 2, CV_8UC1);
  grey.at<uchar>(0, 0) = 0;
  grey.at<uchar>(0, 1) = 100;
  grey.at<uchar>(1, 0) = 200;
  grey.at<uchar>(1, 1) = 255;
  write_image(dir_ / "m.png", grey);
  const cv::Mat mask = read_mask(dir_ / "m.png");
  EXPECT_EQ(mask.at<uchar>(0, 1), 0);
  EXPECT_EQ(mask.at<uchar>(1, 0), 255);
}

TEST_F(ImageTest, ListImagesSortsAndSkipsOtherFiles) {
  write_image(dir_ / "b.PNG", gradient_rgb(2, 2));
  write_image(dir_ / "a.jpg", gradient_rgb(2, 2));
  std::ofstream(dir_ / "notes.txt") << "x";
  const auto images = list_images(dir_);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].filename(), "a.jpg");
  EXPECT_EQ(images[1].filename(), "b.PNG");
  EXPECT_THROW(list_images(dir_ / "nope"), Error);
}

}  // namespace
}  // namespace hs
