// The page's files (client/web/static/), embedded in the program at build time
// (embed_static.cmake writes static_files_data.cc), so that sleigh-web serves the page that
// matches its own API from wherever it runs. `--static-dir DIR` serves them from DIR instead,
// to edit the page without a rebuild.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sleigh::web {

struct StaticFile {
  const char* path;  // relative to client/web/static/, e.g. "app.js"
  std::string_view content;
};
const std::vector<StaticFile>& EmbeddedFiles();

// The Content-Type of a file by its extension (html, js, css, png, svg, json; else octet-stream).
const char* MimeOf(const std::string& path);

}  // namespace sleigh::web
