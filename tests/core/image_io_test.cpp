#include "core/formats/image_io.hpp"

#include <gtest/gtest.h>

#include "core/image/canvas.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(ImageIo, PngRoundTripIsExact) {
  testing::TempDir dir;
  ImageRGB img(31, 17);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) img.set(x, y, {std::uint8_t(x * 8), std::uint8_t(y * 15), 77});
  }
  writePng(dir / "a.png", img);
  const ImageRGB back = readPng(dir / "a.png");
  EXPECT_EQ(back.width, 31);
  EXPECT_EQ(back.height, 17);
  EXPECT_EQ(back.pixels, img.pixels);
  ImageGray g{5, 3, {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140}};
  writePngGray(dir / "g.png", g);
  EXPECT_EQ(readPngGray(dir / "g.png").pixels, g.pixels);
  OCCLOOP_EXPECT_THROW_WITH(readPng(dir / "missing.png"), FormatError, "missing.png", "cannot open");
}

TEST(ImageIo, JpegRoundTripIsClose) {
  testing::TempDir dir;
  ImageRGB img(64, 48, {200, 120, 40});
  writeJpeg(dir / "a.jpg", img, 95);
  const ImageRGB back = readJpeg(dir / "a.jpg");
  ASSERT_EQ(back.width, 64);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.get(10, 10)[c], img.get(10, 10)[c], 3);
  testing::writeText(dir / "bad.jpg", "not a jpeg");
  OCCLOOP_EXPECT_THROW_WITH(readJpeg(dir / "bad.jpg"), FormatError, "bad.jpg", "not a readable JPEG");
}

TEST(Canvas, DrawsWhereAsked) {
  Canvas c(40, 40, {255, 255, 255});
  c.fillPolygon({{5, 5}, {20, 5}, {20, 20}, {5, 20}}, {255, 0, 0});
  c.line({0, 35}, {39, 35}, {0, 0, 255}, 3.0);
  const ImageRGB img = c.toImage();
  EXPECT_EQ(img.get(12, 12), (Rgb{255, 0, 0}));
  EXPECT_EQ(img.get(30, 12), (Rgb{255, 255, 255}));
  EXPECT_EQ(img.get(20, 35), (Rgb{0, 0, 255}));
}

}  // namespace
}  // namespace occloop
