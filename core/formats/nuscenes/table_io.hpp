#pragma once
// Reading and writing the JSON tables of one nuScenes version folder (e.g. <dataroot>/v1.0-mini).
//
// Reading streams each file through a SAX parser into the compact row structs, so the memory
// used is that of the structs, not of a JSON document (v1.0-trainval's ~1.3 GB of JSON loads in
// a few GB). A malformed row throws TableError naming the file, the row, its token and the field.

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/formats/nuscenes/tables.hpp"

namespace occloop::nuscenes {

class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TableReadOptions {
  int threads = 0;  // 0: one per hardware thread (tables are parsed in parallel)
};

// Reads every table of the folder. All tables but lidarseg are required.
Tables readTables(const std::filesystem::path& version_dir, const TableReadOptions& options = {});

// Parses one table's file; exposed for tests and tools.
std::vector<SampleData> readSampleDataTable(const std::filesystem::path& file);
std::vector<SampleAnnotation> readSampleAnnotationTable(const std::filesystem::path& file);

// Writes every table (lidarseg only when non-empty) in the devkit's layout, each file through a
// temporary name so an interrupted write never leaves a half table under the real name.
void writeTables(const Tables& tables, const std::filesystem::path& version_dir);

// Streams rows of one table to a file, for tables too large to hold (benchmarks, generators).
template <class Row>
class TableWriter {
 public:
  explicit TableWriter(const std::filesystem::path& file);
  ~TableWriter();
  TableWriter(const TableWriter&) = delete;
  TableWriter& operator=(const TableWriter&) = delete;
  void write(const Row& row);
  void close();  // finishes the file and moves it into place

 private:
  std::filesystem::path file_, tmp_;
  std::ofstream out_;
  bool first_ = true;
  bool closed_ = false;
};

}  // namespace occloop::nuscenes
