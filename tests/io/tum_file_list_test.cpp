// TUM list parsing and associate.py's timestamp association.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "fake_tum_dataset.hpp"
#include "stillslam/io/tum_file_list.hpp"
#include "stillslam/util/error.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// associate.py transcribed literally (all pairs, sort tuples, greedy, sort by first stamp):
// the reference the windowed implementation must agree with.
std::vector<std::pair<double, double>> associate_py(const std::vector<double>& first,
                                                    const std::vector<double>& second,
                                                    double offset, double max_difference) {
  std::vector<std::tuple<double, double, double>> potential;
  for (const double a : first) {
    for (const double b : second) {
      if (std::abs(a - (b + offset)) < max_difference) {
        potential.emplace_back(std::abs(a - (b + offset)), a, b);
      }
    }
  }
  std::sort(potential.begin(), potential.end());
  std::vector<double> first_keys = first;
  std::vector<double> second_keys = second;
  std::vector<std::pair<double, double>> matches;
  for (const auto& [difference, a, b] : potential) {
    const auto ia = std::find(first_keys.begin(), first_keys.end(), a);
    const auto ib = std::find(second_keys.begin(), second_keys.end(), b);
    if (ia != first_keys.end() && ib != second_keys.end()) {
      first_keys.erase(ia);
      second_keys.erase(ib);
      matches.emplace_back(a, b);
    }
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

std::vector<std::pair<double, double>> as_stamps(const std::vector<TimestampMatch>& matches,
                                                 const std::vector<double>& first,
                                                 const std::vector<double>& second) {
  std::vector<std::pair<double, double>> stamps;
  for (const auto& m : matches) {
    stamps.emplace_back(first[m.first], second[m.second]);
  }
  return stamps;
}

TEST(TumListAssociation, GreedyBySmallestDifferenceNotByNearestNeighbour) {
  // 1.02 is closer to 1.015 than 1.00 is, so 1.00 stays unmatched.
  const auto matches = associate_timestamps({1.00, 1.02}, {1.015}, 0.0, 0.02);
  ASSERT_EQ(matches.size(), 1U);
  EXPECT_EQ(matches[0].first, 1U);
  EXPECT_EQ(matches[0].second, 0U);
}

TEST(TumListAssociation, DifferenceMustBeStrictlyBelowTheMaximum) {
  EXPECT_TRUE(associate_timestamps({1.0}, {1.5}, 0.0, 0.5).empty());
  EXPECT_EQ(associate_timestamps({1.0}, {1.25}, 0.0, 0.5).size(), 1U);
}

TEST(TumListAssociation, TiesGoToTheSmallerFirstStampAsPythonSortsTuples) {
  const auto matches = associate_timestamps({1.0, 2.0}, {1.5}, 0.0, 1.0);
  ASSERT_EQ(matches.size(), 1U);
  EXPECT_EQ(matches[0].first, 0U);
}

TEST(TumListAssociation, OffsetShiftsTheSecondList) {
  const auto matches = associate_timestamps({10.0}, {9.0}, 1.0, 0.02);
  ASSERT_EQ(matches.size(), 1U);
  EXPECT_TRUE(associate_timestamps({10.0}, {9.0}, 0.0, 0.02).empty());
}

TEST(TumListAssociation, EachStampIsUsedOnceAndResultIsSortedByFirstStamp) {
  const std::vector<double> first{3.0, 1.0, 2.0};
  const std::vector<double> second{2.004, 1.001, 3.009, 3.002};
  const auto matches = associate_timestamps(first, second, 0.0, 0.02);
  EXPECT_THAT(
      as_stamps(matches, first, second),
      ::testing::ElementsAre(std::pair{1.0, 1.001}, std::pair{2.0, 2.004}, std::pair{3.0, 3.002}));
}

// Case by case, with stamps that are exact binary fractions.
using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

Pairs as_pairs(const std::vector<TimestampMatch>& matches) {
  Pairs pairs;
  for (const auto& match : matches) {
    pairs.emplace_back(match.first, match.second);
  }
  return pairs;
}

// All stamps below are exact binary fractions so the differences are exact too.
TEST(TumListAssociation, MatchesEachStampToItsClosestPartner) {
  const std::vector<double> first{1.0, 2.0, 3.0};
  const std::vector<double> second{0.9375, 2.0625, 2.9375, 5.0};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 0.125)),
            (Pairs{{0, 0}, {1, 1}, {2, 2}}));
}

TEST(TumListAssociation, MaxDifferenceIsAStrictBound) {
  const std::vector<double> first{1.0};
  EXPECT_TRUE(associate_timestamps(first, std::vector<double>{1.5}, 0.0, 0.5).empty());
  EXPECT_TRUE(associate_timestamps(first, std::vector<double>{0.5}, 0.0, 0.5).empty());
  EXPECT_EQ(as_pairs(associate_timestamps(first, std::vector<double>{1.4375}, 0.0, 0.5)),
            (Pairs{{0, 0}}));
}

TEST(TumListAssociation, EqualDifferencesGoToTheSmallerFirstStamp) {
  // (0.5, 1.0, 1.5) sorts before (0.5, 2.0, 1.5), as Python sorts the tuples.
  const std::vector<double> first{1.0, 2.0};
  const std::vector<double> second{1.5};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 1.0)), (Pairs{{0, 0}}));
}

TEST(TumListAssociation, EqualDifferencesWithTheSameFirstStampGoToTheSmallerSecondStamp) {
  const std::vector<double> first{1.0};
  const std::vector<double> second{0.5, 1.5};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 1.0)), (Pairs{{0, 0}}));
}

TEST(TumListAssociation, IsGreedyOnTheSmallestDifferenceNotAMaximumMatching) {
  // 1.0 <-> 0.625 (0.375) is taken first, which leaves 0.0 and 1.625 unmatched although
  // 0.0 <-> 0.625 and 1.0 <-> 1.625 (both 0.625) would pair everything.
  const std::vector<double> first{0.0, 1.0};
  const std::vector<double> second{0.625, 1.625};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 1.0)), (Pairs{{1, 0}}));
}

TEST(TumListAssociation, UsesEachStampAtMostOnceAndSortsByFirstStamp) {
  const std::vector<double> first{1.0, 1.25, 1.5, 1.75};
  const std::vector<double> second{1.125, 1.6875};
  // Candidates by difference: (1.75,1.6875) 0.0625, (1.5,1.6875) 0.1875 blocked,
  // (1.0,1.125) = (1.25,1.125) = 0.125 -> smaller first stamp wins.
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 0.25)), (Pairs{{0, 0}, {3, 1}}));
}

TEST(TumListAssociation, OffsetIsAddedToTheSecondStamps) {
  const std::vector<double> first{10.0, 11.0};
  const std::vector<double> second{0.0, 1.0};
  EXPECT_TRUE(associate_timestamps(first, second, 0.0, 0.02).empty());
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 10.0, 0.02)), (Pairs{{0, 0}, {1, 1}}));
}

TEST(TumListAssociation, AgreesWithTheLiteralAssociatePyOnRandomStreams) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  std::bernoulli_distribution drop(0.1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> first;
    std::vector<double> second;
    for (int i = 0; i < 200; ++i) {
      const double t = 1305031452.0 + i / 30.0;
      if (!drop(random)) {
        first.push_back(t + jitter(random));
      }
      if (!drop(random)) {
        second.push_back(t + 0.015 + jitter(random));
      }
    }
    for (const double max_difference : {0.005, 0.02, 0.05}) {
      EXPECT_EQ(as_stamps(associate_timestamps(first, second, 0.0, max_difference), first, second),
                associate_py(first, second, 0.0, max_difference))
          << "trial " << trial << " max_difference " << max_difference;
    }
  }
}

TEST(TumListAssociation, FullFreiburg1DeskListsGiveAssociatePysCounts) {
  STILLSLAM_REQUIRE_SHARED(folder, "data/tum/rgbd_dataset_freiburg1_desk_9frames");
  std::vector<double> rgb;
  std::vector<double> depth;
  for (const auto& e : read_tum_list(folder / "rgb_full_sequence.txt", 1)) {
    rgb.push_back(e.timestamp);
  }
  for (const auto& e : read_tum_list(folder / "depth_full_sequence.txt", 1)) {
    depth.push_back(e.timestamp);
  }
  EXPECT_EQ(rgb.size(), 613U);
  EXPECT_EQ(depth.size(), 595U);
  // TUM's associate.py run on the same two files gives 573 pairs at 0.02 s and 90 at 0.005 s.
  const auto matches = associate_timestamps(rgb, depth, 0.0, 0.02);
  EXPECT_EQ(matches.size(), 573U);
  EXPECT_EQ(associate_timestamps(rgb, depth, 0.0, 0.005).size(), 90U);
  EXPECT_EQ(as_stamps(matches, rgb, depth), associate_py(rgb, depth, 0.0, 0.02));
}

TEST(ReadTumList, SkipsCommentsAndBlankLinesAndAcceptsTabsAndCommas) {
  test::TempDir dir;
  const auto file = dir / "list.txt";
  test::write_file(file, "# comment\n\n1.5 rgb/a.png\r\n2.5\trgb/b.png\n  \n3.5,rgb/c.png\n");
  const auto entries = read_tum_list(file, 1);
  ASSERT_EQ(entries.size(), 3U);
  EXPECT_DOUBLE_EQ(entries[0].timestamp, 1.5);
  EXPECT_EQ(entries[0].fields, std::vector<std::string>{"rgb/a.png"});
  EXPECT_EQ(entries[0].line, 3U);
  EXPECT_EQ(entries[1].fields, std::vector<std::string>{"rgb/b.png"});
  EXPECT_EQ(entries[2].line, 6U);
  EXPECT_EQ(entries[2].fields, std::vector<std::string>{"rgb/c.png"});
}

struct BrokenList {
  std::string name;
  std::string text;
  std::string problem;
};

class BrokenTumList : public ::testing::TestWithParam<BrokenList> {};

TEST_P(BrokenTumList, ThrowsErrorNamingFileAndLine) {
  test::TempDir dir;
  const auto file = dir / (GetParam().name + ".txt");
  test::write_file(file, GetParam().text);
  EXPECT_THAT([&] { (void)read_tum_list(file, 1); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr(GetParam().name + ".txt"), HasSubstr(GetParam().problem))));
}

INSTANTIATE_TEST_SUITE_P(
    Lists, BrokenTumList,
    ::testing::Values(
        BrokenList{"not_a_number", "# x\n1.0 a.png\nabc b.png\n",
                   "line 3: timestamp 'abc' is not a number"},
        BrokenList{"missing_name", "1.0 a.png\n2.0\n",
                   "line 2: expected 2 values (a timestamp and 1), found 1"},
        BrokenList{"extra_value", "1.0 a.png extra\n",
                   "line 1: expected 2 values (a timestamp and 1), found 3"},
        BrokenList{"duplicate", "1.0 a.png\n1.0 b.png\n",
                   "line 2: timestamp 1.0 is a duplicate of line 1's 1; timestamps must increase"},
        BrokenList{"decreasing", "2.0 a.png\n1.0 b.png\n",
                   "line 2: timestamp 1.0 is before line 1's 2"},
        BrokenList{"infinite", "inf a.png\n", "line 1: timestamp 'inf' is not a number"}),
    [](const auto& info) { return info.param.name; });

TEST(ReadTumList, MissingFileIsAnError) {
  test::TempDir dir;
  EXPECT_THAT([&] { (void)read_tum_list(dir / "absent.txt", 1); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("absent.txt"), HasSubstr("cannot be opened"))));
}

}  // namespace
}  // namespace stillslam
