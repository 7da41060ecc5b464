#include "stillslam/report/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stillslam/report/html_text.hpp"

namespace stillslam {
namespace {

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void include(double value) {
    if (std::isfinite(value)) {
      low = std::min(low, value);
      high = std::max(high, value);
    }
  }
  [[nodiscard]] bool empty() const { return !(low <= high); }
  [[nodiscard]] double span() const { return high - low; }
  void pad_if_flat() {
    if (empty()) {
      low = 0.0;
      high = 1.0;
    } else if (span() <= 0.0) {
      const double pad = std::abs(low) > 0.0 ? 0.05 * std::abs(low) : 0.5;
      low -= pad;
      high += pad;
    }
  }
};

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return fmt::format("{:.{}f}", std::abs(value) < step * 1e-6 ? 0.0 : value, decimals);
}

}  // namespace

std::vector<double> nice_ticks(double low, double high, int target) {
  std::vector<double> ticks;
  if (!(high > low) || target < 1) {
    return ticks;
  }
  const double raw_step = (high - low) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = magnitude;
  for (const double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw_step) {
      break;
    }
  }
  for (double tick = std::ceil(low / step) * step; tick <= high + step * 1e-9; tick += step) {
    ticks.push_back(tick);
  }
  return ticks;
}

std::string SvgLinePlot::render() const {
  constexpr double left = 62.0;
  constexpr double right = 16.0;
  constexpr double top = 34.0;
  constexpr double bottom = 46.0;
  const double plot_w = style_.width - left - right;
  const double plot_h = style_.height - top - bottom;

  Range x_range;
  Range y_range;
  for (const auto& series : series_) {
    for (const double x : series.x)
      x_range.include(x);
    for (const double y : series.y)
      y_range.include(y);
  }
  x_range.pad_if_flat();
  y_range.pad_if_flat();
  if (style_.equal_aspect) {
    // Grow the tighter axis so one unit has the same length on screen in x and y.
    const double units_per_px = std::max(x_range.span() / plot_w, y_range.span() / plot_h);
    const double x_mid = 0.5 * (x_range.low + x_range.high);
    const double y_mid = 0.5 * (y_range.low + y_range.high);
    x_range = {x_mid - 0.5 * units_per_px * plot_w, x_mid + 0.5 * units_per_px * plot_w};
    y_range = {y_mid - 0.5 * units_per_px * plot_h, y_mid + 0.5 * units_per_px * plot_h};
  }
  const auto px = [&](double x) { return left + (x - x_range.low) / x_range.span() * plot_w; };
  const auto py = [&](double y) { return top + (y_range.high - y) / y_range.span() * plot_h; };

  std::string svg = fmt::format(
      R"svg(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" )svg"
      R"svg(font-family="sans-serif" font-size="11">)svg"
      "\n",
      style_.width, style_.height);
  svg += fmt::format(R"svg(<text x="{}" y="18" font-size="13" font-weight="bold">{}</text>)svg"
                     "\n",
                     left, html_escape(style_.title));
  svg +=
      fmt::format(R"svg(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#888"/>)svg"
                  "\n",
                  left, top, plot_w, plot_h);
  const auto x_ticks = nice_ticks(x_range.low, x_range.high);
  const auto y_ticks = nice_ticks(y_range.low, y_range.high);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  for (const double tick : x_ticks) {
    svg += fmt::format(R"svg(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#eee"/>)svg"
                       R"svg(<text x="{0:.1f}" y="{3}" text-anchor="middle">{4}</text>)svg"
                       "\n",
                       px(tick), top, top + plot_h, top + plot_h + 14, tick_label(tick, x_step));
  }
  for (const double tick : y_ticks) {
    svg += fmt::format(R"svg(<line x1="{0}" y1="{2:.1f}" x2="{1}" y2="{2:.1f}" stroke="#eee"/>)svg"
                       R"svg(<text x="{3}" y="{4:.1f}" text-anchor="end">{5}</text>)svg"
                       "\n",
                       left, left + plot_w, py(tick), left - 5, py(tick) + 4,
                       tick_label(tick, y_step));
  }
  svg += fmt::format(R"svg(<text x="{}" y="{}" text-anchor="middle">{}</text>)svg"
                     "\n",
                     left + plot_w / 2, style_.height - 8, html_escape(style_.x_label));
  svg += fmt::format(
      R"svg(<text x="14" y="{0}" text-anchor="middle" transform="rotate(-90 14 {0})">{1}</text>)svg"
      "\n",
      top + plot_h / 2, html_escape(style_.y_label));

  double legend_x = left + 8;
  for (const auto& series : series_) {
    std::string points;
    const std::size_t n = std::min(series.x.size(), series.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(series.x[i]) && std::isfinite(series.y[i])) {
        points += fmt::format("{:.1f},{:.1f} ", px(series.x[i]), py(series.y[i]));
      }
    }
    svg += fmt::format(R"svg(<polyline fill="none" stroke="{}" stroke-width="1.4" points="{}"/>)svg"
                       "\n",
                       html_escape(series.colour), points);
    svg += fmt::format(R"svg(<rect x="{0:.0f}" y="{1}" width="12" height="3" fill="{2}"/>)svg"
                       R"svg(<text x="{3:.0f}" y="{4}">{5}</text>)svg"
                       "\n",
                       legend_x, top + 10, html_escape(series.colour), legend_x + 16, top + 14,
                       html_escape(series.label));
    legend_x += 30.0 + 6.5 * static_cast<double>(series.label.size());
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace stillslam
