#pragma once
// The TUM RGB-D benchmark's text lists (rgb.txt, depth.txt, associations.txt) and its
// timestamp association (associate.py).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace stillslam {

struct TumListEntry {
  double timestamp = 0.0;
  std::vector<std::string> fields;  // the values after the timestamp
  std::size_t line = 0;             // 1-based line number in the file
};

// Reads "timestamp value..." lines. As in associate.py, lines starting with '#' are comments and
// spaces, tabs and commas all separate values; blank lines are skipped. Stricter than
// associate.py, every line must have exactly `values_after_timestamp` values and a numeric
// timestamp, and timestamps must increase strictly (a duplicate would silently replace a frame
// in associate.py's dictionary). Throws Error naming the file and the line.
std::vector<TumListEntry> read_tum_list(const std::filesystem::path& file,
                                        std::size_t values_after_timestamp);

// Parses a timestamp field; throws Error naming the file and line when it is not a number.
double parse_tum_timestamp(const std::filesystem::path& file, std::size_t line,
                           const std::string& text);

struct TimestampMatch {
  std::size_t first = 0;   // index into the first list
  std::size_t second = 0;  // index into the second list
};

// TUM's associate.py: every pair with |a - (b + offset)| < max_difference is a candidate; the
// candidates are taken greedily in order of (difference, a, b), each stamp used at most once,
// and the matches are returned sorted by the first list's stamp. The lists need not be sorted.
// Pairs colour with depth frames here, and ground truth with estimates for the ATE
// (eval/ate.cpp), as the TUM tools do both.
std::vector<TimestampMatch> associate_timestamps(const std::vector<double>& first,
                                                 const std::vector<double>& second, double offset,
                                                 double max_difference);

}  // namespace stillslam
