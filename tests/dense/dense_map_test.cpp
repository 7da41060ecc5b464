// The dense map of a synthetic room people walk through (synth's dynamic scenario, exact depth,
// ground-truth masks and poses): with each keyframe's mask of the moving objects applied the
// people do not enter the map, without it they do; the room itself is mapped either way.
// The keyframes here are every 4th frame at its ground-truth pose with the ground-truth mask as
// its dynamic mask: what is under test is the dense stage (masking, fusion, export, and the
// measurement the bench uses), not the detector (synth's movers are not COCO objects).
#include <gtest/gtest.h>

#include <filesystem>

#include "stillslam/dense/dense_map_builder.hpp"
#include "stillslam/dense/people_in_map.hpp"
#include "stillslam/dense/point_cloud_ply.hpp"
#include "stillslam/synth/dataset_writer.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kFrames = 48;
constexpr int kKeyframeStep = 4;

synth::SynthSettings room_settings() {
  synth::SynthSettings settings;
  settings.scenario = synth::SynthScenario::dynamic;
  settings.frames = kFrames;
  settings.seed = 3;
  settings.texel_size = 0.006;  // coarser textures build faster; the layout is the same
  return settings.with_image_size(kWidth, kHeight);
}

struct DenseRun {
  DenseMapReport report;
  PeopleInMap people;
  std::size_t ply_points = 0;
};

class DenseMapOfTheDynamicRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new test::TempDir();
    synth::write_synthetic_dataset(room_settings(), *temp_ / "room");
  }
  static void TearDownTestSuite() {
    delete temp_;
    temp_ = nullptr;
  }

  // `free_space`: Dense.freeSpaceCheck.
  static DenseRun build(bool with_masks, bool free_space, const std::string& name) {
    const fs::path room = *temp_ / "room";
    const fs::path out = *temp_ / name;
    fs::create_directories(out);
    const synth::SynthSettings synth = room_settings();
    const RgbdDataset dataset = RgbdDataset::open_tum(room);
    const TumFrameSequence frames(dataset, RgbdImageExpectations{kWidth, kHeight, 5000.0, true});
    const std::optional<GroundTruthMasks> masks = GroundTruthMasks::find(room);
    EXPECT_TRUE(masks.has_value());
    CameraRig rig;
    rig.camera = PinholeCamera(synth.fx, synth.fy, synth.cx, synth.cy, kWidth, kHeight);

    Trajectory keyframes;
    std::vector<KeyframeRecord> records;
    const Trajectory& ground_truth = *dataset.ground_truth();
    for (std::size_t i = 0; i < ground_truth.size(); i += kKeyframeStep) {
      const StampedPose& pose = ground_truth[i];
      keyframes.push_back(pose);
      records.push_back(
          {pose.timestamp, pose.pose,
           with_masks ? RunLengthMask::encode(masks->load(pose.timestamp)) : RunLengthMask()});
    }
    DenseSettings settings;
    settings.free_space.enabled = free_space;
    settings.write_masks = true;
    DenseRun run;
    run.report = build_dense_map(frames, records, rig, settings, out);
    const SurfaceCloud cloud = read_ply(out / "dense_map.ply");
    run.ply_points = cloud.size();
    const OccupancyMap occupancy = OccupancyMap::read(out / "dense_map.bt");
    const SurfaceIndex surface(cloud, settings.voxel_size);
    run.people = people_in_map(KeyframeImages(frames, rig), keyframes, *masks, occupancy, surface,
                               rig.camera, settings, out);
    return run;
  }

  static test::TempDir* temp_;
};

test::TempDir* DenseMapOfTheDynamicRoom::temp_ = nullptr;

TEST_F(DenseMapOfTheDynamicRoom, PeopleStayOutWithTheirMasksAndGoInWithout) {
  const DenseRun masked = build(true, false, "masked");
  const DenseRun unmasked = build(false, false, "unmasked");
  const std::size_t keyframes = (kFrames + kKeyframeStep - 1) / kKeyframeStep;
  for (const DenseRun* run : {&masked, &unmasked}) {
    EXPECT_EQ(run->report.keyframes, keyframes);
    EXPECT_EQ(run->ply_points, run->report.surface_points);
    EXPECT_GT(run->report.surface_points, 20000U);  // the room is there either way
    EXPECT_GT(run->report.occupied_leaves, 1000U);
    EXPECT_GT(run->report.coloured_points, 0U);
  }
  EXPECT_GT(masked.report.masked_keyframes, 0U);
  EXPECT_EQ(unmasked.report.masked_keyframes, 0U);
  // The same ground-truth people points are asked about in both maps.
  ASSERT_GT(masked.people.points, 5000U);
  EXPECT_EQ(masked.people.points, unmasked.people.points);
  std::cout << "people's points in the map, masked / unmasked: octomap "
            << masked.people.occupied_share() << " / " << unmasked.people.occupied_share()
            << ", tsdf surface " << masked.people.surface_share() << " / "
            << unmasked.people.surface_share() << " (" << masked.people.points << " points)\n";
  EXPECT_LE(masked.people.occupied_share(), 0.01);
  EXPECT_LE(masked.people.surface_share(), 0.01);
  EXPECT_GE(unmasked.people.occupied_share(), 0.2);
  EXPECT_GE(unmasked.people.surface_share(), 0.2);
  EXPECT_EQ(masked.report.transient_keyframes, 0U);  // the check was off
  // Where the points that stayed came from, by each keyframe's fusion mask: every point found
  // has one origin; without masks every person is a detector miss, fused whole.
  for (const DenseRun* run : {&masked, &unmasked}) {
    EXPECT_EQ(run->people.keyframes_with_fusion_masks, run->people.keyframes);
    EXPECT_EQ(run->people.occupied_origins.total(), run->people.in_occupied_leaf);
    EXPECT_EQ(run->people.surface_origins.total(), run->people.on_surface);
  }
  EXPECT_EQ(unmasked.people.occupied_origins.missed, unmasked.people.in_occupied_leaf);
  EXPECT_EQ(masked.people.occupied_origins.missed, 0U);  // the masks are the ground truth's
}

TEST_F(DenseMapOfTheDynamicRoom, TheFreeSpaceCheckRemovesWhatOthersSawThroughAndKeepsTheRoom) {
  const DenseRun unmasked = build(false, false, "without");
  const DenseRun checked = build(false, true, "checked");
  const DenseRun both = build(true, true, "both");
  std::cout << "people's points in the map, no masks without / with the free-space check: "
            << "octomap " << unmasked.people.occupied_share() << " / "
            << checked.people.occupied_share() << ", tsdf surface "
            << unmasked.people.surface_share() << " / " << checked.people.surface_share()
            << "; masks and check: " << both.people.occupied_share() << " / "
            << both.people.surface_share() << "; still points on the surface "
            << unmasked.people.static_surface_share() << " / "
            << checked.people.static_surface_share() << " / " << both.people.static_surface_share()
            << "; surface points " << unmasked.report.surface_points << " / "
            << checked.report.surface_points << " / " << both.report.surface_points << "\n";
  EXPECT_GT(checked.report.transient_keyframes, 0U);
  EXPECT_GT(checked.report.transient_pixels, 0U);
  // Part of the people is gone by the keyframes' evidence alone (measured: 82 % -> 64 % of
  // their points in an occupied leaf, 98 % -> 77 % on the surface with the check alone; with
  // the check's readings spread over the person too, Dense.spreadMask, 82 % -> 7.2 % and
  // 98 % -> 15 %. The bound was set after the first measurement, as a guard: most of a person
  // here is never seen through, since it stays in view for the whole 1.6 s clip and moves less
  // than its width between keyframes)...
  EXPECT_LE(checked.people.occupied_share(), 0.9 * unmasked.people.occupied_share());
  EXPECT_LE(checked.people.surface_share(), 0.9 * unmasked.people.surface_share());
  // ... with the masks too, no more of them than with the masks alone (the first test: 1 %).
  EXPECT_LE(both.people.occupied_share(), 0.01);
  EXPECT_LE(both.people.surface_share(), 0.01);
  // The walls stay: the still scene's points find the surface as often (within 1 point in 100).
  ASSERT_GT(unmasked.people.static_points, 100000U);
  EXPECT_GE(checked.people.static_surface_share(), unmasked.people.static_surface_share() - 0.01);
  EXPECT_GE(both.people.static_surface_share(), unmasked.people.static_surface_share() - 0.01);
}

}  // namespace
}  // namespace stillslam
