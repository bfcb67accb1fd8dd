#pragma once
// What the fuzz targets share: the input as a file (the readers under test take paths), and the
// rule of every target: a malformed input may only end in an error the project throws on purpose
// (std::runtime_error and its subclasses: FormatError, TableError, ConfigError, ...). Anything
// else (a crash, a sanitizer report, std::bad_alloc, std::length_error, a library's own exception
// escaping) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace occloop::fuzz {

// Writes the input to <tmp>/occloop-fuzz-<pid>/<name> (one folder per process) and returns it.
inline std::filesystem::path inputFile(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("occloop-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `f`, accepting the project's errors.
template <class F>
void expectCleanRejection(F&& f) {
  try {
    f();
  } catch (const std::runtime_error&) {
  }
}

}  // namespace occloop::fuzz
