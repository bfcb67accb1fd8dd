#pragma once
// The folder a results site is written into: pages and copied files at '/'-separated paths relative
// to the site's root, so that every link is relative and the site can be moved.

#include <filesystem>
#include <string>
#include <string_view>

namespace occloop::report {

class SiteWriter {
 public:
  explicit SiteWriter(std::filesystem::path root) : root_(std::move(root)) {}

  void page(const std::string& rel, std::string_view html);
  // Copies `src` to `rel`; returns `rel`, or "" when `src` is not a regular file.
  std::string copy(const std::filesystem::path& src, const std::string& rel);
  void write(const std::string& rel, std::string_view bytes);

  // The path from the page at `page_rel` to the site's root: "" or "../" repeated.
  static std::string rootFrom(const std::string& page_rel);
  // The link from the page at `page_rel` to `target_rel`.
  static std::string href(const std::string& page_rel, const std::string& target_rel) {
    return rootFrom(page_rel) + target_rel;
  }

  const std::filesystem::path& root() const { return root_; }
  int pages() const { return pages_; }
  int files() const { return files_; }

 private:
  std::filesystem::path root_;
  int pages_ = 0;
  int files_ = 0;
};

}  // namespace occloop::report
