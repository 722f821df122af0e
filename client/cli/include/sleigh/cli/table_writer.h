// Rows of named numbers as CSV, JSON lines or an aligned table for people. Output is collected
// in a string so a command prints all or nothing.
#pragma once

#include <string>
#include <vector>

#include "sleigh/cli/args.h"

namespace sleigh::cli {

enum class Format { kCsv, kJsonl, kTable };
Format ParseFormat(const std::string& text);  // csv | jsonl | table

class TableWriter {
 public:
  TableWriter(Format format, std::vector<std::string> columns);
  void Row(const std::vector<double>& values);
  // Everything written so far (header included for CSV and tables).
  const std::string& text() const { return text_; }

 private:
  Format format_;
  std::vector<std::string> columns_;
  std::string text_;
};

// %.10g, with non-finite values as null (JSON) or nan (CSV/table).
std::string FormatNumber(double value, Format format);

}  // namespace sleigh::cli
