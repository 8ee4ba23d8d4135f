#include "plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace caustics::bench {

namespace {

// Distinguishable on white (Okabe-Ito palette).
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000", "#F0E442"};

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;  // in axis space (log10 when log)
  double map(double v) const { return log ? std::log10(v) : v; }
  bool ok(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
  std::vector<double> ticks() const {  // in data space
    std::vector<double> t;
    if (log) {
      // Decades; under 3 of them in range, also 2 and 5 times each.
      const bool fine = std::ceil(hi) - std::floor(lo) < 3.0;
      for (double e = std::floor(lo); e <= std::ceil(hi) + 1e-9; e += 1.0) {
        for (double m : {1.0, 2.0, 5.0}) {
          if (m != 1.0 && !fine) continue;
          const double v = std::log10(m) + e;
          if (v >= lo - 1e-9 && v <= hi + 1e-9) t.push_back(m * std::pow(10.0, e));
        }
      }
      if (t.size() < 2) t = {std::pow(10.0, lo), std::pow(10.0, hi)};
      return t;
    }
    const double span = hi - lo;
    const double raw = span / 5.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * mag >= raw) {
        step = m * mag;
        break;
      }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step)
      t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
    return t;
  }
};

void fit(Axis& a, const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!a.ok(v)) continue;
    lo = std::min(lo, a.map(v));
    hi = std::max(hi, a.map(v));
  }
  if (!std::isfinite(lo)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (hi - lo < 1e-12) {
    const double pad = a.log ? 0.5 : std::max(std::abs(lo) * 0.1, 1.0);
    lo -= pad;
    hi += pad;
  }
  const double pad = 0.05 * (hi - lo);
  a.lo = lo - pad;
  a.hi = hi + pad;
  if (!a.log && lo >= 0.0 && a.lo < 0.0) a.lo = 0.0;  // a non-negative quantity starts at 0
}

}  // namespace

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string svgText(const Plot& plot) {
  constexpr double kW = 720, kH = 480, kL = 80, kR = 200, kT = 40, kB = 60;
  const double pw = kW - kL - kR, ph = kH - kT - kB;
  Axis ax, ay;
  ax.log = plot.logX;
  ay.log = plot.logY;
  std::vector<double> xs, ys;
  for (const Series& s : plot.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (ax.ok(s.x[i]) && ay.ok(s.y[i])) {
        xs.push_back(s.x[i]);
        ys.push_back(s.y[i]);
      }
    }
  }
  fit(ax, xs);
  fit(ay, ys);
  const auto px = [&](double v) { return kL + (ax.map(v) - ax.lo) / (ax.hi - ax.lo) * pw; };
  const auto py = [&](double v) { return kT + ph - (ay.map(v) - ay.lo) / (ay.hi - ay.lo) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" viewBox=\"0 0 " << kW << " " << kH << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kL + pw / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">"
    << escape(plot.title) << "</text>\n";
  // Grid and ticks.
  for (double t : ax.ticks()) {
    const double x = px(t);
    o << "<line x1=\"" << x << "\" y1=\"" << kT << "\" x2=\"" << x << "\" y2=\"" << kT + ph
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << x << "\" y=\"" << kT + ph + 16
      << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  }
  for (double t : ay.ticks()) {
    const double y = py(t);
    o << "<line x1=\"" << kL << "\" y1=\"" << y << "\" x2=\"" << kL + pw << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << kL - 6 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << num(t) << "</text>\n";
  }
  o << "<rect x=\"" << kL << "\" y=\"" << kT << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << kL + pw / 2 << "\" y=\"" << kH - 18 << "\" text-anchor=\"middle\">"
    << escape(plot.xLabel) << (plot.logX ? " (log)" : "") << "</text>\n"
    << "<text x=\"18\" y=\"" << kT + ph / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << kT + ph / 2 << ")\">"
    << escape(plot.yLabel) << (plot.logY ? " (log)" : "") << "</text>\n";
  if (xs.empty()) {
    o << "<text x=\"" << kL + pw / 2 << "\" y=\"" << kT + ph / 2
      << "\" text-anchor=\"middle\">no data</text>\n";
  }
  for (size_t si = 0; si < plot.series.size(); ++si) {
    const Series& s = plot.series[si];
    const char* colour = kColours[si % std::size(kColours)];
    std::ostringstream pts;
    size_t n = 0;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!ax.ok(s.x[i]) || !ay.ok(s.y[i])) continue;
      pts << (n++ ? " " : "") << px(s.x[i]) << "," << py(s.y[i]);
      if (s.markers) {
        o << "<circle cx=\"" << px(s.x[i]) << "\" cy=\"" << py(s.y[i]) << "\" r=\"3\" fill=\""
          << colour << "\"/>\n";
      }
    }
    if (s.line && n > 1) {
      o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\""
        << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"" << pts.str() << "\"/>\n";
    }
    const double ly = kT + 14 + 18 * double(si);
    o << "<line x1=\"" << kL + pw + 12 << "\" y1=\"" << ly - 4 << "\" x2=\"" << kL + pw + 32
      << "\" y2=\"" << ly - 4 << "\" stroke=\"" << colour << "\" stroke-width=\"2\""
      << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n<text x=\"" << kL + pw + 38
      << "\" y=\"" << ly << "\">" << escape(s.name) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f.flush()) throw std::runtime_error(path.string() + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot rename into place");
  }
}

void Csv::add(std::vector<std::string> row) {
  if (row.size() != m_header.size()) {
    throw std::logic_error("csv row has " + std::to_string(row.size()) + " fields, header " +
                           std::to_string(m_header.size()));
  }
  m_rows.push_back(std::move(row));
}

std::string Csv::text() const {
  const auto field = [](const std::string& f) {
    if (f.find_first_of(",\"\n") == std::string::npos) return f;
    std::string q = "\"";
    for (char c : f)
      q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out;
  const auto line = [&](const std::vector<std::string>& r) {
    for (size_t i = 0; i < r.size(); ++i)
      out += (i ? "," : "") + field(r[i]);
    out += "\n";
  };
  line(m_header);
  for (const auto& r : m_rows)
    line(r);
  return out;
}

}  // namespace caustics::bench
