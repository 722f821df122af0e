#include "sleigh/cli/table_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sleigh::cli {

Format ParseFormat(const std::string& text) {
  if (text == "csv") return Format::kCsv;
  if (text == "jsonl") return Format::kJsonl;
  if (text == "table") return Format::kTable;
  throw UsageError("--format: '" + text + "', expected csv, jsonl or table");
}

std::string FormatNumber(double value, Format format) {
  if (!std::isfinite(value)) return format == Format::kJsonl ? "null" : "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

namespace {
// Right-aligned in `width`, always at least one space before it.
std::string Pad(const std::string& s, size_t width) {
  return s.size() + 1 >= width ? " " + s : std::string(width - s.size(), ' ') + s;
}
constexpr size_t kTableWidth = 11;
size_t Width(const std::string& column) { return std::max(kTableWidth, column.size() + 2); }
}  // namespace

TableWriter::TableWriter(Format format, std::vector<std::string> columns)
    : format_(format), columns_(std::move(columns)) {
  if (format_ == Format::kCsv) {
    for (size_t i = 0; i < columns_.size(); ++i) text_ += (i ? "," : "") + columns_[i];
    text_ += '\n';
  } else if (format_ == Format::kTable) {
    for (const auto& c : columns_) text_ += Pad(c, Width(c));
    text_ += '\n';
  }
}

void TableWriter::Row(const std::vector<double>& values) {
  switch (format_) {
    case Format::kCsv:
      for (size_t i = 0; i < values.size(); ++i)
        text_ += (i ? "," : "") + FormatNumber(values[i], format_);
      break;
    case Format::kJsonl:
      text_ += '{';
      for (size_t i = 0; i < values.size(); ++i)
        text_ += (i ? ",\"" : "\"") + columns_[i] + "\":" + FormatNumber(values[i], format_);
      text_ += '}';
      break;
    case Format::kTable:
      for (size_t i = 0; i < values.size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.5g", values[i]);
        text_ += Pad(buf, i < columns_.size() ? Width(columns_[i]) : kTableWidth);
      }
      break;
  }
  text_ += '\n';
}

}  // namespace sleigh::cli
