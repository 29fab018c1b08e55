#include "reports/internal/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reports/internal/escape.h"
#include "reports/internal/number_text.h"

namespace ccert::reports::internal {

std::string Coord(double v) {
  // Far outside any viewBox; the clamp keeps huge data values from printing 300 digits.
  v = std::isnan(v) ? 0.0 : std::clamp(v, -1e6, 1e6);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

void Range::Include(double x) {
  if (!std::isfinite(x)) return;
  if (empty) {
    lo = hi = x;
    empty = false;
    return;
  }
  lo = std::min(lo, x);
  hi = std::max(hi, x);
}

void Range::Pad(double fraction) {
  if (empty) return;
  if (hi - lo <= 0.0) {
    const double half = std::max(0.5, std::abs(lo) * 0.1);
    lo -= half;
    hi += half;
  }
  const double pad = (hi - lo) * fraction;
  lo -= pad;
  hi += pad;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(hi - lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  // Integer multiples of the step, so ticks never drift and a range too narrow for its
  // magnitude (1e15 + [0, 1]) cannot loop; near-zero ticks snap to 0, never "-1.1e-16".
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  if (!(last - first < 100.0)) return ticks;
  const int count = static_cast<int>(last - first);
  for (int i = 0; i <= count; ++i) {
    const double t = (first + i) * step;
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::vector<size_t> DecimateIndices(size_t n, const std::vector<const std::vector<double>*>& series,
                                    size_t max_points) {
  std::vector<size_t> out;
  if (n == 0) return out;
  if (n <= max_points || series.empty()) {
    out.resize(n);
    for (size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  const size_t buckets = std::max<size_t>(1, max_points / (2 * series.size()));
  out.push_back(0);
  for (size_t b = 0; b < buckets; ++b) {
    const size_t begin = b * n / buckets;
    const size_t end = (b + 1) * n / buckets;
    for (const std::vector<double>* s : series) {
      size_t arg_min = n, arg_max = n;
      for (size_t i = begin; i < end && i < s->size(); ++i) {
        const double v = (*s)[i];
        if (!std::isfinite(v)) continue;
        if (arg_min == n || v < (*s)[arg_min]) arg_min = i;
        if (arg_max == n || v > (*s)[arg_max]) arg_max = i;
      }
      if (arg_min != n) out.push_back(arg_min);
      if (arg_max != n) out.push_back(arg_max);
    }
  }
  out.push_back(n - 1);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

PlotArea::PlotArea(double left, double top, double width, double height, Range x, Range y)
    : left_(left), top_(top), width_(width), height_(height), x_(x), y_(y) {}

double PlotArea::X(double x) const { return left_ + (x - x_.lo) / (x_.hi - x_.lo) * width_; }

double PlotArea::Y(double y) const { return top_ + (y_.hi - y) / (y_.hi - y_.lo) * height_; }

std::string PlotArea::Axes(std::string_view x_label, std::string_view y_label) const {
  std::string s = "<g class=\"axes\">";
  const double bottom = top_ + height_;
  for (double t : NiceTicks(x_.lo, x_.hi, 8)) {
    const std::string x = Coord(X(t));
    s += VerticalLine("grid", t);
    s += "<line class=\"tick\" x1=\"" + x + "\" y1=\"" + Coord(bottom) + "\" x2=\"" + x +
         "\" y2=\"" + Coord(bottom + 5) + "\"/>";
    s += "<text class=\"tick-label\" x=\"" + x + "\" y=\"" + Coord(bottom + 18) +
         "\" text-anchor=\"middle\">" + Significant(t, 4) + "</text>";
  }
  for (double t : NiceTicks(y_.lo, y_.hi, 6)) {
    const std::string y = Coord(Y(t));
    s += HorizontalLine("grid", t);
    s += "<line class=\"tick\" x1=\"" + Coord(left_ - 5) + "\" y1=\"" + y + "\" x2=\"" +
         Coord(left_) + "\" y2=\"" + y + "\"/>";
    s += "<text class=\"tick-label\" x=\"" + Coord(left_ - 8) + "\" y=\"" + Coord(Y(t) + 4) +
         "\" text-anchor=\"end\">" + Significant(t, 4) + "</text>";
  }
  s += "<rect class=\"frame\" x=\"" + Coord(left_) + "\" y=\"" + Coord(top_) + "\" width=\"" +
       Coord(width_) + "\" height=\"" + Coord(height_) + "\"/>";
  s += "<text class=\"axis-label\" x=\"" + Coord(left_ + width_ / 2) + "\" y=\"" +
       Coord(bottom + 36) + "\" text-anchor=\"middle\">" + Escape(x_label, Escaping::kHtml) +
       "</text>";
  const std::string yx = Coord(left_ - 50), yy = Coord(top_ + height_ / 2);
  s += "<text class=\"axis-label\" x=\"" + yx + "\" y=\"" + yy +
       "\" text-anchor=\"middle\" transform=\"rotate(-90 " + yx + " " + yy + ")\">" +
       Escape(y_label, Escaping::kHtml) + "</text>";
  s += "</g>";
  return s;
}

std::string PlotArea::VerticalLine(std::string_view css_class, double x) const {
  const std::string xs = Coord(X(x));
  return "<line class=\"" + std::string(css_class) + "\" x1=\"" + xs + "\" y1=\"" + Coord(top_) +
         "\" x2=\"" + xs + "\" y2=\"" + Coord(top_ + height_) + "\"/>";
}

std::string PlotArea::HorizontalLine(std::string_view css_class, double y) const {
  const std::string ys = Coord(Y(y));
  return "<line class=\"" + std::string(css_class) + "\" x1=\"" + Coord(left_) + "\" y1=\"" + ys +
         "\" x2=\"" + Coord(left_ + width_) + "\" y2=\"" + ys + "\"/>";
}

std::string PlotArea::ClipPath(std::string_view id) const {
  return "<clipPath id=\"" + Escape(id, Escaping::kHtml) + "\"><rect x=\"" + Coord(left_) +
         "\" y=\"" + Coord(top_) + "\" width=\"" + Coord(width_) + "\" height=\"" + Coord(height_) +
         "\"/></clipPath>";
}

std::string PlotArea::PathData(const std::vector<double>& xs, const std::vector<double>& ys,
                               const std::vector<size_t>& indices) const {
  std::string d;
  bool pen_down = false;
  for (size_t i : indices) {
    if (i >= xs.size() || i >= ys.size() || !std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      pen_down = false;
      continue;
    }
    d += pen_down ? " L" : (d.empty() ? "M" : " M");
    d += Coord(X(xs[i])) + " " + Coord(Y(ys[i]));
    pen_down = true;
  }
  return d;
}

std::string PlotArea::BandPath(const std::vector<double>& xs, const std::vector<double>& lower,
                               const std::vector<double>& upper,
                               const std::vector<size_t>& indices) const {
  auto usable = [&](size_t k) {
    return k < xs.size() && k < lower.size() && k < upper.size() && std::isfinite(xs[k]) &&
           std::isfinite(lower[k]) && std::isfinite(upper[k]) && lower[k] <= upper[k];
  };
  std::string d;
  size_t i = 0;
  while (i < indices.size()) {
    if (!usable(indices[i])) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < indices.size() && usable(indices[j + 1])) ++j;
    d += d.empty() ? "M" : " M";
    for (size_t k = i; k <= j; ++k)
      d += (k == i ? "" : " L") + Coord(X(xs[indices[k]])) + " " + Coord(Y(upper[indices[k]]));
    for (size_t k = j + 1; k-- > i;)
      d += " L" + Coord(X(xs[indices[k]])) + " " + Coord(Y(lower[indices[k]]));
    d += " Z";
    i = j + 1;
  }
  return d;
}

std::string Legend(const std::vector<LegendEntry>& entries, double x0, double y0, int columns,
                   double column_width) {
  std::string s = "<g class=\"legend\">";
  for (size_t i = 0; i < entries.size(); ++i) {
    const double x = x0 + static_cast<double>(i % static_cast<size_t>(columns)) * column_width;
    const double y = y0 + static_cast<double>(i / static_cast<size_t>(columns)) * 20.0;
    s += "<g class=\"legend-item\" data-item=\"" + entries[i].item + "\" transform=\"translate(" +
         Coord(x) + " " + Coord(y) + ")\">" + entries[i].swatch + "<text x=\"32\" y=\"11\">" +
         entries[i].label + "</text></g>";
  }
  return s + "</g>";
}

int LegendRows(size_t entries, int columns) {
  return static_cast<int>((entries + static_cast<size_t>(columns) - 1) /
                          static_cast<size_t>(columns));
}

std::string RectSwatch(std::string_view css_class) {
  return "<rect class=\"" + std::string(css_class) + "\" width=\"24\" height=\"14\"/>";
}

std::string LineSwatch(std::string_view css_class) {
  return "<line class=\"" + std::string(css_class) + "\" x1=\"0\" y1=\"7\" x2=\"24\" y2=\"7\"/>";
}

}  // namespace ccert::reports::internal
