// The map file: save -> load -> save gives the same bytes, what loads is the map that was saved,
// and each kind of bad file is refused with an error naming the file and the problem.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "persistence/synthetic_map.hpp"
#include "stillslam/persistence/map_decoding.hpp"
#include "stillslam/persistence/map_file.hpp"
#include "stillslam/persistence/map_file_format.hpp"
#include "stillslam/util/byte_io.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/source_tree.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using ::testing::HasSubstr;

class MapFile : public ::testing::Test {
 protected:
  MapFile() : rig_(test::synthetic_rig()), vocabulary_(test::synthetic_vocabulary()) {
    test::build_synthetic_map(map_, rig_, vocabulary_);
    identity_ = test::synthetic_identity(*rig_, vocabulary_);
    bytes_ = encode_map(map_, identity_, 100);
  }

  DecodedMap decode(const std::string& bytes) const {
    return decode_map(bytes, "saved.map", identity_, rig_, vocabulary_);
  }
  // The message decoding `bytes` throws (empty when it does not throw).
  std::string decode_error(const std::string& bytes) const {
    try {
      static_cast<void>(decode(bytes));
    } catch (const Error& error) {
      return error.what();
    }
    return {};
  }
  // `bytes_` with one section's payload replaced, the checksums made to match again.
  std::string with_section(MapSection kind, const std::string& payload) const {
    const auto payloads = parse_map_container(bytes_, "saved.map");
    std::vector<MapSectionBytes> sections;
    for (std::size_t i = 0; i < payloads.size(); ++i) {
      sections.push_back(
          {kMapSections[i], kMapSections[i] == kind ? payload : std::string(payloads[i])});
    }
    return build_map_container(sections);
  }
  std::string section(MapSection kind) const {
    const auto payloads = parse_map_container(bytes_, "saved.map");
    return std::string(payloads[static_cast<std::size_t>(kind) - 1]);
  }

  std::shared_ptr<const CameraRig> rig_;
  Vocabulary vocabulary_;
  Map map_;
  MapIdentity identity_;
  std::string bytes_;
};

TEST_F(MapFile, SaveLoadSaveGivesTheSameBytes) {
  Map loaded;
  DecodedMap decoded = decode(bytes_);
  EXPECT_EQ(decoded.next_frame_id, 100u);
  loaded.adopt(std::move(decoded.contents));
  EXPECT_EQ(encode_map(loaded, identity_, 100), bytes_);
}

TEST_F(MapFile, LoadedMapIsTheSavedOne) {
  Map loaded;
  loaded.adopt(decode(bytes_).contents);
  ASSERT_EQ(loaded.keyframe_count(), map_.keyframe_count());
  ASSERT_EQ(loaded.point_count(), map_.point_count());
  ASSERT_EQ(loaded.line_count(), map_.line_count());
  for (std::size_t k = 0; k < map_.keyframe_count(); ++k) {
    const KeyFrame& saved = *map_.keyframes()[k];
    const KeyFrame& read = *loaded.keyframes()[k];
    EXPECT_EQ(read.id(), saved.id());
    EXPECT_EQ(read.frame_id(), saved.frame_id());
    EXPECT_TRUE(read.pose().matrix().isApprox(saved.pose().matrix(), 1e-15));
    EXPECT_EQ(read.size(), saved.size());
    EXPECT_EQ(cv::norm(read.features().descriptors, saved.features().descriptors, cv::NORM_HAMMING),
              0.0);
    // BoW vectors are recomputed from the descriptors: the same as the saved keyframe's.
    EXPECT_EQ(read.observations().bow, saved.observations().bow);
    EXPECT_EQ(read.observations().feature_vector, saved.observations().feature_vector);
    EXPECT_EQ(read.features().grid.features_in_area(300, 200, 100),
              saved.features().grid.features_in_area(300, 200, 100));
    EXPECT_EQ(read.observations().lines.size(), saved.observations().lines.size());
    EXPECT_EQ(read.parent() == nullptr, saved.parent() == nullptr);
    if (saved.parent() != nullptr) {
      EXPECT_EQ(read.parent()->id(), saved.parent()->id());
    }
    ASSERT_EQ(read.covisibles().size(), saved.covisibles().size());
    for (std::size_t c = 0; c < saved.covisibles().size(); ++c) {
      EXPECT_EQ(read.covisibles()[c]->id(), saved.covisibles()[c]->id());
      EXPECT_EQ(read.weight(read.covisibles()[c]), saved.weight(saved.covisibles()[c]));
    }
    EXPECT_EQ(read.loop_edges().size(), saved.loop_edges().size());
  }
  const MapPoint& saved_point = *map_.points()[5];
  const MapPoint& read_point = *loaded.points()[5];
  EXPECT_EQ(read_point.position(), saved_point.position());
  EXPECT_EQ(read_point.observation_count(), saved_point.observation_count());
  EXPECT_EQ(read_point.max_distance(), saved_point.max_distance());
  EXPECT_EQ(read_point.found_ratio(), saved_point.found_ratio());
  EXPECT_EQ(read_point.reference_keyframe()->id(), saved_point.reference_keyframe()->id());
  const MapLine& read_line = *loaded.lines()[1];
  EXPECT_EQ(read_line.line().moment(), map_.lines()[1]->line().moment());
  EXPECT_EQ(read_line.observations().size(), 2u);
}

TEST_F(MapFile, IdsContinueAfterTheLoadedOnes) {
  Map loaded;
  loaded.adopt(decode(bytes_).contents);
  std::mt19937_64 random(1);
  const Frame frame = test::synthetic_frame(9, rig_, random);
  EXPECT_EQ(loaded.create_keyframe(frame)->id(), map_.next_keyframe_id());
  EXPECT_EQ(loaded.create_point(Eigen::Vector3d::Ones(), nullptr, 0)->id(), map_.next_point_id());
}

TEST_F(MapFile, AdoptRefusesAMapThatIsNotEmpty) {
  EXPECT_THROW(map_.adopt(decode(bytes_).contents), std::logic_error);
}

TEST_F(MapFile, WrongMagicVersionAndTruncationAreNamed) {
  std::string magic = bytes_;
  magic[0] = 'X';
  EXPECT_THAT(decode_error(magic), HasSubstr("saved.map: not a stillslam map file"));
  std::string version = bytes_;
  version[8] = 1;
  EXPECT_THAT(decode_error(version), HasSubstr("format version 1; this build reads version 2"));
  EXPECT_THAT(decode_error(bytes_.substr(0, 12)), HasSubstr("truncated map file header"));
  EXPECT_THAT(decode_error(bytes_.substr(0, bytes_.size() - 10)), HasSubstr("truncated map file"));
  EXPECT_THAT(decode_error(bytes_ + "x"), HasSubstr("unexpected bytes after the last section"));
}

TEST_F(MapFile, ChecksumMismatchNamesTheSection) {
  std::string flipped = bytes_;
  flipped[flipped.size() - 5] ^= 0x10;  // in the graph section
  EXPECT_THAT(decode_error(flipped), HasSubstr("the graph section's checksum does not match"));
  std::string header = bytes_;
  header[16 + 4] ^= 0x01;  // the camera section's size in the table
  EXPECT_THAT(decode_error(header), HasSubstr("header's checksum does not match"));
}

TEST_F(MapFile, AnotherCameraOrVocabularyIsRefused) {
  auto other_rig = std::make_shared<CameraRig>(*rig_);
  other_rig->camera =
      PinholeCamera(520.0, 525.0, 319.5, 239.5, 640, 480, rig_->camera.distortion());
  MapIdentity other_camera = identity_;
  other_camera.rig = *other_rig;
  try {
    static_cast<void>(decode_map(bytes_, "saved.map", other_camera, other_rig, vocabulary_));
    FAIL() << "a map of another camera loaded";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("saved.map: the map was built with another camera: fx is "
                                        "525 in the map and 520 in this run's settings"));
  }
  MapIdentity other_vocabulary = identity_;
  other_vocabulary.vocabulary_sha256 = std::string(64, 'b');
  try {
    static_cast<void>(decode_map(bytes_, "saved.map", other_vocabulary, rig_, vocabulary_));
    FAIL() << "a map of another vocabulary loaded";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("saved.map: the map was built with another vocabulary"));
  }
}

TEST_F(MapFile, CorruptCountsAndIndicesAreRefused) {
  // A point count far beyond what the section holds (with valid checksums).
  std::string points = section(MapSection::points);
  ByteWriter huge;
  huge.u64(1ULL << 40);
  points.replace(0, 8, huge.bytes());
  EXPECT_THAT(decode_error(with_section(MapSection::points, points)),
              HasSubstr("corrupt map file (points section): 1099511627776 points announced"));
  // The first observation's keypoint index set past the keyframe's keypoints.
  std::string observations = section(MapSection::observations);
  ByteWriter index;
  index.u32(100000);
  observations.replace(8 + 1 + 8 + 8, 4, index.bytes());
  EXPECT_THAT(decode_error(with_section(MapSection::observations, observations)),
              HasSubstr("is out of range or repeated"));
  // An observation of a point the file does not hold.
  std::string unknown = section(MapSection::observations);
  ByteWriter id;
  id.u64(987654);
  unknown.replace(8 + 1, 8, id.bytes());
  EXPECT_THAT(decode_error(with_section(MapSection::observations, unknown)),
              HasSubstr("names point 987654, which the file does not hold"));
  // A section with bytes left over.
  EXPECT_THAT(decode_error(with_section(MapSection::counters, section(MapSection::counters) + "z")),
              HasSubstr("1 unexpected bytes at the end of the counters section"));
}

TEST_F(MapFile, FilesAreWrittenAndReadWhole) {
  const test::TempDir dir;
  const auto file = dir / "room.map";
  save_map_file(file, map_, identity_, 100);
  EXPECT_EQ(read_file_bytes(file, "map file"), bytes_);
  Map loaded;
  loaded.adopt(load_map_file(file, identity_, rig_, vocabulary_).contents);
  EXPECT_EQ(loaded.keyframe_count(), 4u);
  try {
    static_cast<void>(load_map_file(dir / "missing.map", identity_, rig_, vocabulary_));
    FAIL() << "a missing file loaded";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("missing.map: map file does not exist"));
  }
}

// The libFuzzer target's seed (fuzz/corpus/map_file/) is this synthetic map saved for the
// fuzzer's camera and vocabulary; it must stay a valid file of the current format.
// STILLSLAM_WRITE_FUZZ_SEED=1 rewrites it after a format change.
TEST_F(MapFile, FuzzSeedIsTheSyntheticMapInTheCurrentFormat) {
  const std::filesystem::path corpus = source_tree_dir() / "fuzz" / "corpus";
  const Vocabulary fuzz_vocabulary = Vocabulary::load(corpus / "vocabulary" / "k3_l2.bin");
  const MapIdentity fuzz_identity = map_identity(*rig_, fuzz_vocabulary);
  const auto seed = corpus / "map_file" / "synthetic.map";
  if (const char* write = std::getenv("STILLSLAM_WRITE_FUZZ_SEED"); write != nullptr) {
    std::filesystem::create_directories(seed.parent_path());
    save_map_file(seed, map_, fuzz_identity, 100);
  }
  DecodedMap decoded = load_map_file(seed, fuzz_identity, rig_, fuzz_vocabulary);
  EXPECT_EQ(decoded.contents.keyframes.size(), map_.keyframe_count());
  // The seed's own contents, encoded again, give its bytes back: it is in the current format.
  // (Not compared with this build's synthetic map byte for byte: the map's floating-point values
  // round differently in the optimised and the sanitizer builds.)
  Map reloaded;
  const std::uint64_t next_frame_id = decoded.next_frame_id;
  reloaded.adopt(std::move(decoded.contents));
  EXPECT_EQ(read_file_bytes(seed, "map file"), encode_map(reloaded, fuzz_identity, next_frame_id));
}

}  // namespace
}  // namespace stillslam
