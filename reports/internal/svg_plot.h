// Drawing helpers for the HTML report (reports/html_report.cc): data ranges with nice ticks, a
// linear data-to-SVG mapping with axes, lines and bands, legends, and the decimation of long
// series for drawing. Standard library only; knows nothing of report.json.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ccert::reports::internal {

/// A closed interval of data values; empty until a finite value is included.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool empty = true;

  /// Widens the range to hold `x`; non-finite values are ignored.
  void Include(double x);
  /// Widens a zero-width range to a unit one around its value, then pads both ends by
  /// `fraction` of the width.
  void Pad(double fraction);
};

/// Tick positions at 1, 2 or 5 × 10^k inside [lo, hi], about `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target);

/// The indices of the points to draw from series of `n` points each: all of them when
/// n <= max_points; else the first, the last, and in each of about max_points / (2 × series)
/// consecutive buckets the indices of every series' minimum and maximum, ascending.
/// Non-finite values never count as extremes. Sampled for display only.
std::vector<size_t> DecimateIndices(size_t n, const std::vector<const std::vector<double>*>& series,
                                    size_t max_points);

/// Maps data to one rectangular plot area of an SVG (y grows upwards in data, downwards in SVG).
class PlotArea {
 public:
  /// Area [left, left + width] × [top, top + height] in SVG units showing x × y; both ranges
  /// must be non-empty with lo < hi.
  PlotArea(double left, double top, double width, double height, Range x, Range y);

  double X(double x) const;
  double Y(double y) const;
  double left() const { return left_; }
  double top() const { return top_; }
  double width() const { return width_; }
  double height() const { return height_; }
  const Range& x_range() const { return x_; }
  const Range& y_range() const { return y_; }

  /// Grid, frame, ticks with their values and the two axis labels (escaped here).
  std::string Axes(std::string_view x_label, std::string_view y_label) const;
  /// A <line class="`css_class`"> across the whole plot area at data x = `x` (vertical) or
  /// data y = `y` (horizontal).
  std::string VerticalLine(std::string_view css_class, double x) const;
  std::string HorizontalLine(std::string_view css_class, double y) const;
  /// A <clipPath id="`id`"> of the plot area.
  std::string ClipPath(std::string_view id) const;
  /// Path data "M x y L x y …" through the points `indices` of (xs, ys); a non-finite
  /// coordinate breaks the line. Empty when no point is finite.
  std::string PathData(const std::vector<double>& xs, const std::vector<double>& ys,
                       const std::vector<size_t>& indices) const;
  /// Path data of closed polygons between `lower` and `upper` over `xs`: for each run of
  /// consecutive `indices` where x, lower and upper are finite and lower <= upper, the upper
  /// boundary forwards and the lower one backwards. Empty when there is no such point.
  std::string BandPath(const std::vector<double>& xs, const std::vector<double>& lower,
                       const std::vector<double>& upper, const std::vector<size_t>& indices) const;

 private:
  double left_, top_, width_, height_;
  Range x_, y_;
};

/// An SVG coordinate with one decimal.
std::string Coord(double v);

/// One entry of a plot's legend.
struct LegendEntry {
  std::string item;    // data-item
  std::string swatch;  // SVG drawn in a 24 × 14 box at the origin
  std::string label;   // already escaped
};

/// The legend at (x0, y0): `columns` entries a row, rows 20 apart, columns `column_width` apart.
std::string Legend(const std::vector<LegendEntry>& entries, double x0, double y0, int columns,
                   double column_width);
/// How many rows Legend draws for `entries` entries.
int LegendRows(size_t entries, int columns);
/// Swatches: a 24 × 14 rectangle, or a horizontal line through its middle, of `css_class`.
std::string RectSwatch(std::string_view css_class);
std::string LineSwatch(std::string_view css_class);

}  // namespace ccert::reports::internal
