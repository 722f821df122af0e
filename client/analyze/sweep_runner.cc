#include "sweep_runner.h"

#include <sys/resource.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sleigh/cli/args.h"
#include "sleigh/cli/table_writer.h"

namespace sleigh::analyze {
namespace {

using Clock = std::chrono::steady_clock;

// User + system CPU time of this process (every thread) [s].
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string HeaderLine(const std::vector<std::string>& columns) {
  std::string s;
  for (size_t i = 0; i < columns.size(); ++i) s += (i ? "," : "") + columns[i];
  return s;
}

std::string RowLine(const std::vector<double>& row) {
  std::string s;
  for (size_t i = 0; i < row.size(); ++i)
    s += (i ? "," : "") + cli::FormatNumber(row[i], cli::Format::kCsv);
  return s + "\n";
}

// index -> complete row line (with its newline).
using Rows = std::map<size_t, std::string>;

// Reads a previous run's file; cuts a torn last line off. Returns false when there is no file.
bool ReadExisting(const std::string& path, const std::string& signature_line,
                  const std::string& header, size_t columns, size_t points, Rows* rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  size_t pos = 0, good_end = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line: dropped below
    const std::string line = text.substr(pos, nl - pos);
    if (line_no == 0 && line != signature_line)
      throw cli::UsageError("--out " + path + " holds another sweep (" + line.substr(0, 80) +
                            "); remove it or choose another file");
    if (line_no == 1 && line != header)
      throw cli::UsageError("--out " + path + ": its columns differ from this sweep's; remove it");
    if (line_no >= 2) {
      const std::vector<std::string> fields = cli::Split(line, ',');
      char* end = nullptr;
      const unsigned long long index = std::strtoull(fields[0].c_str(), &end, 10);
      if (fields.size() != columns || fields[0].empty() || *end != '\0' || index >= points)
        throw std::runtime_error("--out " + path + ": line " + std::to_string(line_no + 1) +
                                 " is not a row of this sweep");
      (*rows)[index] = line + "\n";
    }
    ++line_no;
    pos = good_end = nl + 1;
  }
  if (line_no < 2) return false;  // not even a header: start afresh
  if (good_end != text.size()) {
    std::ofstream fix(path, std::ios::binary | std::ios::trunc);
    fix.write(text.data(), static_cast<std::streamsize>(good_end));
    if (!fix) throw std::runtime_error("--out " + path + ": cannot cut the torn last line");
  }
  return true;
}

void WriteSorted(const std::string& path, const std::string& signature_line,
                 const std::string& header, const Rows& rows) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << signature_line << "\n" << header << "\n";
    for (const auto& [index, line] : rows) out << line;
    if (!out) throw std::runtime_error("--out " + path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("--out " + path + ": rename failed");
}

}  // namespace

std::string RunSweep(const analysis::SweepSpec& spec, const SweepRunOptions& options) {
  const size_t points = analysis::PointCount(spec);
  const std::vector<std::string> columns = analysis::SweepColumns(spec);
  const std::string header = HeaderLine(columns);
  const std::string signature_line = "# sleigh-analyze sweep " + options.signature;

  Rows rows;
  std::FILE* file = nullptr;
  size_t resumed = 0;
  if (!options.out.empty()) {
    const bool existing =
        ReadExisting(options.out, signature_line, header, columns.size(), points, &rows);
    resumed = rows.size();
    file = std::fopen(options.out.c_str(), existing ? "ab" : "wb");
    if (file == nullptr)
      throw std::runtime_error("--out " + options.out + ": cannot open for writing");
    if (!existing) {
      const std::string head = signature_line + "\n" + header + "\n";
      std::fwrite(head.data(), 1, head.size(), file);
      std::fflush(file);
    }
  }
  std::vector<size_t> pending;
  for (size_t i = 0; i < points; ++i)
    if (rows.count(i) == 0) pending.push_back(i);

  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::condition_variable finished;
  size_t done = 0, failed_points = 0;
  std::string error;
  const auto start = Clock::now();
  const double cpu_start = CpuSeconds();
  auto worker = [&] {
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      std::string line;
      bool ok = false;
      try {
        const std::vector<double> row = analysis::EvaluatePoint(spec, pending[k]);
        ok = row[1 + spec.axes.size()] == 1.0;
        line = RowLine(row);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (error.empty()) error = e.what();
        next = pending.size();  // stop the others
        finished.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (file != nullptr) {
        std::fwrite(line.data(), 1, line.size(), file);
        std::fflush(file);
      }
      rows[pending[k]] = line;
      ++done;
      if (!ok) ++failed_points;
      finished.notify_all();
    }
  };
  const int threads = std::max(
      1, std::min<int>(options.threads, static_cast<int>(std::max<size_t>(1, pending.size()))));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    const auto interval = std::chrono::duration<double>(
        options.progress_interval > 0.0 ? options.progress_interval : 3600.0);
    while (done < pending.size() && error.empty()) {
      finished.wait_for(lock, interval);
      if (options.progress_interval <= 0.0) continue;
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      const double rate = done / std::max(seconds, 1e-9);
      std::fprintf(stderr, "sweep: %zu/%zu points (%.1f %%), %.1f points/s, eta %.0f s\n",
                   resumed + done, points, 100.0 * (resumed + done) / points, rate,
                   rate > 0.0 ? (pending.size() - done) / rate : 0.0);
    }
  }
  for (auto& t : pool) t.join();
  if (file != nullptr) std::fclose(file);
  if (!error.empty()) throw std::runtime_error("sweep: " + error);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double cpu_seconds = CpuSeconds() - cpu_start;

  if (options.out.empty()) {
    std::string text = header + "\n";
    for (const auto& [index, line] : rows) text += line;
    return text;
  }
  WriteSorted(options.out, signature_line, header, rows);
  failed_points = 0;  // over every row, resumed ones too
  for (const auto& [index, line] : rows)
    if (cli::Split(line, ',')[1 + spec.axes.size()] != "1") ++failed_points;
  const nlohmann::json summary{{"points", points},
                               {"computed", done},
                               {"resumed", resumed},
                               {"failed_points", failed_points},
                               {"seconds", seconds},
                               {"cpu_seconds", cpu_seconds},
                               {"points_per_second", done / std::max(seconds, 1e-9)},
                               {"threads", threads},
                               {"out", options.out}};
  return summary.dump() + "\n";
}

}  // namespace sleigh::analyze
