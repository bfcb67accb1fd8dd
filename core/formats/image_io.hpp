#pragma once
// PNG (libpng) and JPEG (libjpeg-turbo) reading and writing of RGB rasters, and 8-bit gray PNGs
// (map masks). Errors are FormatError naming the path.

#include <filesystem>
#include <vector>

#include "core/formats/npy.hpp"  // FormatError
#include "core/image/image.hpp"

namespace occloop {

void writePng(const std::filesystem::path& path, const ImageRGB& image);
ImageRGB readPng(const std::filesystem::path& path);  // gray / palette / alpha converted to RGB

struct ImageGray {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};
void writePngGray(const std::filesystem::path& path, const ImageGray& image);
ImageGray readPngGray(const std::filesystem::path& path);  // colour converted to luminance

ImageRGB readJpeg(const std::filesystem::path& path);
ImageRGB decodeJpeg(const std::vector<unsigned char>& bytes, const std::string& what);
void writeJpeg(const std::filesystem::path& path, const ImageRGB& image, int quality = 90);

// A camera image: PNG where the extension says .png, else JPEG (nuScenes' images).
ImageRGB readImage(const std::filesystem::path& path);

}  // namespace occloop
