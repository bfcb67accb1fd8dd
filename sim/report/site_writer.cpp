#include "sim/report/site_writer.hpp"

#include <algorithm>

#include "core/formats/file_io.hpp"

namespace occloop::report {
namespace fs = std::filesystem;

void SiteWriter::write(const std::string& rel, std::string_view bytes) {
  const fs::path path = root_ / fs::path(rel);
  fs::create_directories(path.parent_path());
  writeFileAtomically(path, bytes);
}

void SiteWriter::page(const std::string& rel, std::string_view html) {
  write(rel, html);
  ++pages_;
}

std::string SiteWriter::copy(const fs::path& src, const std::string& rel) {
  if (!fs::is_regular_file(src)) return "";
  const fs::path path = root_ / fs::path(rel);
  fs::create_directories(path.parent_path());
  fs::copy_file(src, path, fs::copy_options::overwrite_existing);
  ++files_;
  return rel;
}

std::string SiteWriter::rootFrom(const std::string& page_rel) {
  std::string up;
  for (auto n = std::count(page_rel.begin(), page_rel.end(), '/'); n > 0; --n) up += "../";
  return up;
}

}  // namespace occloop::report
