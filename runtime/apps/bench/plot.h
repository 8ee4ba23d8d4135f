// Minimal CSV and SVG line/scatter plots for caustics-bench (no plotting library): axes with
// decade or linear ticks, one polyline and/or markers per series, a legend.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace caustics::bench {

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool line = true;     // connect the points in order
  bool markers = true;  // circles at the points
  bool dashed = false;
};

struct Plot {
  std::string title, xLabel, yLabel;
  bool logX = false, logY = false;
  std::vector<Series> series;
};

// The SVG text of a plot. Points that a log axis cannot show (<= 0) and non-finite ones are left
// out; a plot without any drawable point still gets axes and the note "no data".
std::string svgText(const Plot& plot);

// Writes `text` to `path` atomically (temp + rename); throws std::runtime_error naming the path.
void writeText(const std::filesystem::path& path, const std::string& text);

// A CSV table: header + rows, fields quoted where they hold a comma or quote.
class Csv {
 public:
  explicit Csv(std::vector<std::string> header) : m_header(std::move(header)) {}
  // A row with as many fields as the header (std::logic_error naming both counts otherwise).
  void add(std::vector<std::string> row);
  std::string text() const;
  bool empty() const { return m_rows.empty(); }

 private:
  std::vector<std::string> m_header;
  std::vector<std::vector<std::string>> m_rows;
};

// A number for CSV/SVG: shortest round-trip-ish %.6g; "inf"/"nan" as such.
std::string num(double v);

}  // namespace caustics::bench
