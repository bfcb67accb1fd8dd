#pragma once
// Whole-file reading and crash-safe writing (a temporary name, then a rename), shared by the
// format writers so an interrupted write never leaves half a file under the real name.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace occloop {

// Throws FormatError naming the path when the file cannot be opened or read, or is not a regular
// file (a FIFO would block the reader, a device never end).
std::vector<char> readFileBytes(const std::filesystem::path& path);
std::string readFileText(const std::filesystem::path& path);
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);
// A label as a file or folder name: every character but letters and digits becomes '_'.
std::string fileSafeName(std::string_view label);
// A name with '-' and '.' kept (a log window's "scene@12.0"): the episode folders of the closed
// loop on logs.
std::string fileFolderName(std::string_view name);
// True for a name that stays inside the folder it is joined to: letters, digits, '_', '-' and
// '.', not empty, not "." or "..".
bool isSafeFileName(std::string_view name);
// `dir / name` for a name taken from data or a config (a token, a scene name, a channel): throws
// FormatError naming `what` and the name unless isSafeFileName(name), so nothing lands outside `dir`.
std::filesystem::path childPath(const std::filesystem::path& dir, std::string_view name, std::string_view what);
// Throws FormatError naming the path when it exists and is not a regular file.
void requireRegularFileIfPresent(const std::filesystem::path& path);

}  // namespace occloop
