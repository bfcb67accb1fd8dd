#include "core/formats/image_io.hpp"

#include "core/formats/file_io.hpp"

#include <png.h>
#include <turbojpeg.h>

#include <cstdio>
#include <fstream>
#include <memory>

namespace occloop {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr openFile(const std::filesystem::path& path, const char* mode) {
  if (mode[0] == 'r') requireRegularFileIfPresent(path);
  FilePtr f(std::fopen(path.c_str(), mode));
  if (!f) {
    throw FormatError(path.string() + (mode[0] == 'r' ? ": cannot open (does the file exist?)"
                                                      : ": cannot open for writing"));
  }
  return f;
}

[[noreturn]] void pngError(png_structp png, png_const_charp msg) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  throw FormatError(*what + ": PNG error: " + msg);
}
void pngWarning(png_structp, png_const_charp) {}

void writePngRows(const std::filesystem::path& path, int width, int height, int color_type,
                  const std::uint8_t* data, int channels) {
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    FilePtr f = openFile(tmp, "wb");
    std::string what = path.string();
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &what, pngError, pngWarning);
    png_infop info = png_create_info_struct(png);
    try {
      png_init_io(png, f.get());
      png_set_IHDR(png, info, width, height, 8, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                   PNG_FILTER_TYPE_DEFAULT);
      png_write_info(png, info);
      for (int y = 0; y < height; ++y) {
        png_write_row(png, const_cast<png_bytep>(data + static_cast<std::size_t>(y) * width * channels));
      }
      png_write_end(png, nullptr);
    } catch (...) {
      png_destroy_write_struct(&png, &info);
      throw;
    }
    png_destroy_write_struct(&png, &info);
  }
  std::filesystem::rename(tmp, path);
}

// Reads any PNG into 8-bit rows with `channels` = 3 (RGB) or 1 (gray).
std::vector<std::uint8_t> readPngRows(const std::filesystem::path& path, int channels, int& width, int& height) {
  FilePtr f = openFile(path, "rb");
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    throw FormatError(path.string() + ": not a PNG file");
  }
  std::string what = path.string();
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &what, pngError, pngWarning);
  png_infop info = png_create_info_struct(png);
  std::vector<std::uint8_t> out;
  try {
    png_init_io(png, f.get());
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    width = static_cast<int>(png_get_image_width(png, info));
    height = static_cast<int>(png_get_image_height(png, info));
    const int color = png_get_color_type(png, info);
    if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
    if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    png_set_strip_alpha(png);
    const bool is_gray = (color & PNG_COLOR_MASK_COLOR) == 0;
    if (channels == 3 && is_gray) png_set_gray_to_rgb(png);
    if (channels == 1 && !is_gray) png_set_rgb_to_gray_fixed(png, 1, -1, -1);
    png_read_update_info(png, info);
    out.resize(static_cast<std::size_t>(width) * height * channels);
    for (int y = 0; y < height; ++y) png_read_row(png, out.data() + static_cast<std::size_t>(y) * width * channels, nullptr);
    png_read_end(png, nullptr);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

}  // namespace

void writePng(const std::filesystem::path& path, const ImageRGB& image) {
  writePngRows(path, image.width, image.height, PNG_COLOR_TYPE_RGB, image.pixels.data(), 3);
}

ImageRGB readPng(const std::filesystem::path& path) {
  ImageRGB img;
  img.pixels = readPngRows(path, 3, img.width, img.height);
  return img;
}

void writePngGray(const std::filesystem::path& path, const ImageGray& image) {
  writePngRows(path, image.width, image.height, PNG_COLOR_TYPE_GRAY, image.pixels.data(), 1);
}

ImageGray readPngGray(const std::filesystem::path& path) {
  ImageGray img;
  img.pixels = readPngRows(path, 1, img.width, img.height);
  return img;
}

ImageRGB decodeJpeg(const std::vector<unsigned char>& bytes, const std::string& what) {
  tjhandle tj = tjInitDecompress();
  if (!tj) throw FormatError(what + ": cannot initialise the JPEG decoder");
  std::unique_ptr<void, decltype(&tjDestroy)> guard(tj, &tjDestroy);
  int w = 0, h = 0, subsamp = 0, colorspace = 0;
  if (tjDecompressHeader3(tj, bytes.data(), bytes.size(), &w, &h, &subsamp, &colorspace) != 0) {
    throw FormatError(what + ": not a readable JPEG (" + tjGetErrorStr2(tj) + ")");
  }
  ImageRGB img(w, h);
  if (tjDecompress2(tj, bytes.data(), bytes.size(), img.pixels.data(), w, 0, h, TJPF_RGB, TJFLAG_ACCURATEDCT) != 0) {
    if (tjGetErrorCode(tj) == TJERR_FATAL) {
      throw FormatError(what + ": corrupt JPEG (" + tjGetErrorStr2(tj) + ")");
    }
  }
  return img;
}

ImageRGB readJpeg(const std::filesystem::path& path) {
  const auto raw = readFileBytes(path);
  return decodeJpeg(std::vector<unsigned char>(raw.begin(), raw.end()), path.string());
}

void writeJpeg(const std::filesystem::path& path, const ImageRGB& image, int quality) {
  tjhandle tj = tjInitCompress();
  if (!tj) throw FormatError(path.string() + ": cannot initialise the JPEG encoder");
  std::unique_ptr<void, decltype(&tjDestroy)> guard(tj, &tjDestroy);
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  if (tjCompress2(tj, image.pixels.data(), image.width, 0, image.height, TJPF_RGB, &buf, &size, TJSAMP_420, quality,
                  TJFLAG_ACCURATEDCT) != 0) {
    throw FormatError(path.string() + ": JPEG encoding failed (" + tjGetErrorStr2(tj) + ")");
  }
  std::unique_ptr<unsigned char, decltype(&tjFree)> buf_guard(buf, &tjFree);
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buf), size));
}

ImageRGB readImage(const std::filesystem::path& path) {
  return path.extension() == ".png" ? readPng(path) : readJpeg(path);
}

}  // namespace occloop
