# Run at build time (cmake -P): writes OUTPUT, a source that defines NAMESPACE::embeddedFiles(), the
# bytes of each of FILES (a ;-list of name=path) as byte arrays (no string literal limits, any
# byte). Used for the results browser's assets (sim/report/), so a site can be written anywhere.
set(body "")
set(table "")
set(index 0)
foreach(entry IN LISTS FILES)
  string(FIND "${entry}" "=" eq)
  string(SUBSTRING "${entry}" 0 ${eq} name)
  math(EXPR start "${eq} + 1")
  string(SUBSTRING "${entry}" ${start} -1 path)
  file(READ "${path}" hex HEX)
  string(LENGTH "${hex}" hex_length)
  math(EXPR size "${hex_length} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(APPEND body "const unsigned char kFile${index}[] = {${bytes}0x00};\n")
  string(APPEND table "      {\"${name}\", {reinterpret_cast<const char*>(kFile${index}), ${size}}},\n")
  math(EXPR index "${index} + 1")
endforeach()
file(WRITE "${OUTPUT}.tmp" "// Generated at build time by cmake/EmbedFiles.cmake: do not edit.
#include <string_view>
#include <utility>
#include <vector>
namespace ${NAMESPACE} {
namespace {
${body}}  // namespace
const std::vector<std::pair<std::string_view, std::string_view>>& embeddedFiles() {
  static const std::vector<std::pair<std::string_view, std::string_view>> files = {
${table}  };
  return files;
}
}  // namespace ${NAMESPACE}
")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
