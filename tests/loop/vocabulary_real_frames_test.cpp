// Place recognition on real frames: a small vocabulary trained on some 7-Scenes frames must
// rank a query frame's near neighbour (2 frames, 1/15 s later) first among frames far apart.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "stillslam/loop/bow_database.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/loop/vocabulary_images.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

cv::Mat frame_descriptors(const std::filesystem::path& sequence, int frame) {
  char name[64];
  std::snprintf(name, sizeof name, "frame-%06d.color.jpg", frame);
  const auto grey = read_training_grey(sequence / "rgb" / name);
  if (!grey) {
    ADD_FAILURE() << name << " is not an 8-bit image";
    return {};
  }
  return extract_descriptors_for_vocabulary(*grey);
}

TEST(VocabularyRealFrames, QueryRanksTheNeighbouringFrameFirst) {
  STILLSLAM_REQUIRE_SHARED(sequence, "data/7scenes_redkitchen_f000-599");
  constexpr int kSpacing = 40;  // database frames 1.3 s apart
  constexpr int kPlaces = 15;   // frames 0 .. 560

  // Training frames lie between the places, so no query or database frame is trained on.
  std::vector<cv::Mat> training;
  for (int place = 0; place < kPlaces; ++place) {
    training.push_back(frame_descriptors(sequence, place * kSpacing + kSpacing / 2));
  }
  VocabularySettings settings;
  settings.branching = 8;
  settings.depth = 3;
  const auto vocabulary = Vocabulary::train(training, settings);
  EXPECT_GT(vocabulary.word_count(), 400U);

  BowDatabase database(vocabulary.word_count());
  for (int place = 0; place < kPlaces; ++place) {
    const int neighbour = place * kSpacing + 2;
    database.add(static_cast<ImageId>(neighbour),
                 vocabulary.transform(frame_descriptors(sequence, neighbour)));
  }
  int ranked_first = 0;
  for (int place = 0; place < kPlaces; ++place) {
    const int query = place * kSpacing;
    const auto results =
        database.query(vocabulary.transform(frame_descriptors(sequence, query)), 2);
    ASSERT_EQ(results.size(), 2U);
    const bool first = results[0].image == static_cast<ImageId>(query + 2);
    ranked_first += first ? 1 : 0;
    std::printf("query %3d: best %3llu (%.3f), second %3llu (%.3f)%s\n", query,
                static_cast<unsigned long long>(results[0].image), results[0].score,
                static_cast<unsigned long long>(results[1].image), results[1].score,
                first ? "" : "  <- neighbour not first");
  }
  EXPECT_GE(ranked_first, 13) << "of " << kPlaces << " queries";
}

}  // namespace
}  // namespace stillslam
