# Writes OUT, a C++ file with every file of FILES (comma-separated, relative to BASE) as a byte array and
# the table EmbeddedFiles() (static_files.h). Run at build time by client/web/CMakeLists.txt
# whenever a file of client/web/static/ changes.
string(REPLACE "," ";" FILES "${FILES}")
set(arrays "")
set(table "")
set(i 0)
foreach(f IN LISTS FILES)
  file(READ "${BASE}/${f}" hex HEX)
  string(LENGTH "${hex}" n)
  math(EXPR n "${n} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(APPEND arrays "const unsigned char k${i}[] = {${bytes}0};\n")
  string(APPEND table "      {\"${f}\", std::string_view(reinterpret_cast<const char*>(k${i}), ${n})},\n")
  math(EXPR i "${i} + 1")
endforeach()
set(text "// Generated from client/web/static/ by client/web/embed_static.cmake: do not edit.
#include \"static_files.h\"

namespace sleigh::web {
namespace {

${arrays}
}  // namespace

const std::vector<StaticFile>& EmbeddedFiles() {
  static const std::vector<StaticFile> files = {
${table}  };
  return files;
}

}  // namespace sleigh::web
")
file(WRITE "${OUT}.tmp" "${text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
