#include "stillslam/io/tum_file_list.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <tuple>

#include <fmt/format.h>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::vector<std::string> split_values(const std::string& line) {
  std::vector<std::string> values;
  std::string current;
  for (const char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
      if (!current.empty()) {
        values.push_back(std::move(current));
        current.clear();
      }
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) {
    values.push_back(std::move(current));
  }
  return values;
}

}  // namespace

double parse_tum_timestamp(const std::filesystem::path& file, std::size_t line,
                           const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end || !std::isfinite(value)) {
    throw Error(file, fmt::format("line {}: timestamp '{}' is not a number", line, text));
  }
  return value;
}

std::vector<TumListEntry> read_tum_list(const std::filesystem::path& file,
                                        std::size_t values_after_timestamp) {
  std::ifstream in(file);
  if (!in) {
    throw Error(file, "cannot be opened for reading");
  }
  std::vector<TumListEntry> entries;
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.front() == '#') {
      continue;
    }
    std::vector<std::string> values = split_values(text);
    if (values.empty()) {
      continue;
    }
    if (values.size() != values_after_timestamp + 1) {
      throw Error(file, fmt::format("line {}: expected {} values (a timestamp and {}), found {}: "
                                    "'{}'",
                                    line, values_after_timestamp + 1, values_after_timestamp,
                                    values.size(), text));
    }
    TumListEntry entry;
    entry.timestamp = parse_tum_timestamp(file, line, values.front());
    entry.fields.assign(std::make_move_iterator(values.begin() + 1),
                        std::make_move_iterator(values.end()));
    entry.line = line;
    if (!entries.empty() && entry.timestamp <= entries.back().timestamp) {
      throw Error(file, fmt::format("line {}: timestamp {} is {} line {}'s {}; timestamps must "
                                    "increase",
                                    line, values.front(),
                                    entry.timestamp == entries.back().timestamp ? "a duplicate of"
                                                                                : "before",
                                    entries.back().line, entries.back().timestamp));
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

std::vector<TimestampMatch> associate_timestamps(const std::vector<double>& first,
                                                 const std::vector<double>& second, double offset,
                                                 double max_difference) {
  // Candidate search through the second list sorted by stamp; the window is widened slightly
  // and every candidate then passes associate.py's exact test, so the set is identical.
  std::vector<std::size_t> by_stamp(second.size());
  std::iota(by_stamp.begin(), by_stamp.end(), 0);
  std::stable_sort(by_stamp.begin(), by_stamp.end(),
                   [&](std::size_t l, std::size_t r) { return second[l] < second[r]; });

  struct Candidate {
    double difference;
    double a;
    double b;
    std::size_t first;
    std::size_t second;
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double a = first[i];
    const double slack = max_difference + 1e-9 * (1.0 + std::abs(a));
    const auto low = std::lower_bound(by_stamp.begin(), by_stamp.end(), a - offset - slack,
                                      [&](std::size_t j, double v) { return second[j] < v; });
    for (auto it = low; it != by_stamp.end() && second[*it] <= a - offset + slack; ++it) {
      const double difference = std::abs(a - (second[*it] + offset));
      if (difference < max_difference) {
        candidates.push_back({difference, a, second[*it], i, *it});
      }
    }
  }
  // Python sorts the (difference, a, b) tuples lexicographically.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& l, const Candidate& r) {
    return std::tie(l.difference, l.a, l.b) < std::tie(r.difference, r.a, r.b);
  });
  std::vector<bool> first_used(first.size(), false);
  std::vector<bool> second_used(second.size(), false);
  std::vector<TimestampMatch> matches;
  for (const auto& c : candidates) {
    if (!first_used[c.first] && !second_used[c.second]) {
      first_used[c.first] = true;
      second_used[c.second] = true;
      matches.push_back({c.first, c.second});
    }
  }
  std::sort(matches.begin(), matches.end(), [&](const TimestampMatch& l, const TimestampMatch& r) {
    return std::tie(first[l.first], l.first) < std::tie(first[r.first], r.first);
  });
  return matches;
}

}  // namespace stillslam
