#pragma once
// Report.*: what `stillslam run` keeps for report.html beyond its trajectory and statistics. It
// only draws frames the tracker already returned: tracking is the same with any value.
namespace stillslam {

struct ReportSettings {
  // Report.thumbnails: frames drawn with their kept and rejected keypoints for the report's
  // strip, evenly spaced over the run (first and last included); 0 = none.
  int thumbnails = 12;
  // Report.thumbnailWidth (px): the pictures are scaled down to this width; the strip shows
  // them smaller and a click shows one at this size.
  int thumbnail_width = 480;
  // Report.thumbnailQuality: their JPEG quality, 1..100.
  int thumbnail_quality = 85;
};

}  // namespace stillslam
