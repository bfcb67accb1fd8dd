#include "core/formats/file_io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/formats/format_error.hpp"

namespace occloop {

void requireRegularFileIfPresent(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw FormatError(path.string() + ": not a regular file (a folder, FIFO or device cannot be read as one)");
  }
}

bool isSafeFileName(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

std::filesystem::path childPath(const std::filesystem::path& dir, std::string_view name, std::string_view what) {
  if (!isSafeFileName(name)) {
    throw FormatError(std::string(what) + " '" + std::string(name) + "' cannot name a file inside " + dir.string() +
                      " (allowed: letters, digits, '_', '-', '.'; not '.' or '..')");
  }
  return dir / name;
}

std::vector<char> readFileBytes(const std::filesystem::path& path) {
  requireRegularFileIfPresent(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string() + ": cannot open (does the file exist?)");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  std::vector<char> bytes(size);
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) throw FormatError(path.string() + ": read failed");
  return bytes;
}

std::string readFileText(const std::filesystem::path& path) {
  const auto bytes = readFileBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::ofstream out(tmp, std::ios::binary);
  if (!out) throw FormatError(path.string() + ": cannot open for writing: " + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();  // a full disk may show only here, as the buffer is flushed
  if (!out) {
    const int err = errno;
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);  // no half file left beside the real name
    throw FormatError(path.string() + ": write failed: " + std::strerror(err));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw FormatError(path.string() + ": cannot move the written file into place: " + ec.message());
  }
}

std::string fileSafeName(std::string_view label) {
  std::string out;
  for (char c : label) out.push_back(std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  return out;
}

std::string fileFolderName(std::string_view name) {
  std::string out;
  for (char c : name) out.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_');
  return out;
}

}  // namespace occloop
