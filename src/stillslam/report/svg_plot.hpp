#pragma once
// A small SVG line-plot writer for the HTML report: axes with "nice" ticks, several named
// series, an optional equal-aspect mode for trajectory views. No external libraries.
#include <string>
#include <vector>

namespace stillslam {

struct PlotSeries {
  std::string label;
  std::string colour;  // any CSS colour
  std::vector<double> x;
  std::vector<double> y;
};

struct PlotStyle {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 560;
  int height = 380;
  bool equal_aspect = false;  // same metres per pixel on both axes (trajectory views)
};

class SvgLinePlot {
 public:
  explicit SvgLinePlot(PlotStyle style) : style_(std::move(style)) {}
  void add(PlotSeries series) { series_.push_back(std::move(series)); }
  [[nodiscard]] std::string render() const;

 private:
  PlotStyle style_;
  std::vector<PlotSeries> series_;
};

// Tick positions covering [low, high] with 1-2-5 steps, about `target` of them.
std::vector<double> nice_ticks(double low, double high, int target = 6);

}  // namespace stillslam
