// The lines OpenCV's YAML parser would hang on are refused; ordinary files pass.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "stillslam/util/error.hpp"
#include "stillslam/util/opencv_yaml.hpp"

namespace stillslam {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(OpenCvYamlCheck, AcceptsDocumentMarkersAloneAndCommentRules) {
  EXPECT_NO_THROW(check_yaml_for_opencv("a.yaml", "%YAML:1.0\n---\nCamera.fx: 500\n"));
  EXPECT_NO_THROW(check_yaml_for_opencv("a.yaml", "%YAML:1.0\n--- \t\r\n--- # second\n"));
  EXPECT_NO_THROW(check_yaml_for_opencv("a.yaml", "#-------------\na: ----x\n"));
  EXPECT_NO_THROW(check_yaml_for_opencv("a.yaml", ""));
  EXPECT_NO_THROW(
      check_yaml_for_opencv("a.yaml", "a: 1\n... # end\n\n# note\n%YAML:1.0\n---\nb: 2\n"));
  EXPECT_NO_THROW(check_yaml_for_opencv("a.yaml", "a: 1\n...\n"));
  EXPECT_NO_THROW(check_yaml_for_opencv("a.yaml", "a: ...\nb: x...\n"));
}

// The inputs fuzz/euroc_camera_fuzzer found: OpenCV 4.6's parser loops forever on them.
TEST(OpenCvYamlCheck, RefusesAValueOnADocumentMarkersLineNamingFileAndLine) {
  EXPECT_THAT([] { check_yaml_for_opencv("sensor.yaml", "----S--\n----\n "); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("sensor.yaml"), HasSubstr("line 1"),
                                                    HasSubstr("document marker"))));
  EXPECT_THAT([] { check_yaml_for_opencv("s.yaml", "%YAML:1.0\n--- - a\n--- -\n "); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("s.yaml"), HasSubstr("line 2"), HasSubstr("'--- - a'"))));
}

// Found by the CI run's short fuzz pass: after a "..." document end OpenCV skips three characters
// and loops for ever on a '-' that does not start "---".
TEST(OpenCvYamlCheck, RefusesContentAfterADocumentEndNamingFileAndLines) {
  EXPECT_THAT([] { check_yaml_for_opencv("sensor.yaml", "a: 1\n...\n-x\n"); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("sensor.yaml"), HasSubstr("line 3"), HasSubstr("'-x'"),
                        HasSubstr("document end marker '...' of line 2"))));
  EXPECT_THAT([] { check_yaml_for_opencv("s.yaml", "a: 1\n  ...-x\n"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("s.yaml"), HasSubstr("line 2"),
                                                    HasSubstr("document end marker's line"))));
}

// Found by scripts/fuzz.sh with a YAML dictionary: OpenCV's base64 reader loops for ever on
// "[!!binary |[[...\x01..."; and its recursion per nesting level has no limit.
TEST(OpenCvYamlCheck, RefusesBinaryDataAndDeepNesting) {
  for (const char* text : {"a: !!binary |\n  AAAA\n", "[!!binary |[[[[\x01[#", "a: !^binary x\n",
                           "a: !<tag:yaml.org,2002:binary> x\n"}) {
    EXPECT_THAT([&] { check_yaml_for_opencv("sensor.yaml", text); },
                ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("sensor.yaml"), HasSubstr("line "),
                                                      HasSubstr("binary (base64)"))))
        << text;
  }
  EXPECT_THAT([] { check_yaml_for_opencv("s.yaml", "a: 1\nb: " + std::string(65, '[') + "\n"); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("s.yaml"), HasSubstr("line 2"), HasSubstr("more than 64 deep"))));
  // Depth counts what is still open: many flow sequences one after another are fine, and
  // brackets inside quotes or comments do not count.
  std::string flat = "a: [";
  for (int i = 0; i < 200; ++i) {
    flat += "[1], ";
  }
  flat += "[2]]\nb: '" + std::string(100, '[') + "' # " + std::string(100, '{') + "\n";
  EXPECT_NO_THROW(check_yaml_for_opencv("s.yaml", flat));
  EXPECT_NO_THROW(check_yaml_for_opencv(
      "s.yaml", "m: !!opencv-matrix\n  rows: 1\n  cols: 1\n  dt: d\n  data: [1.0]\n"));
}

// Found by scripts/fuzz.sh: a document whose first line is indented ends at the next line with
// less indentation, where OpenCV skips three characters and loops for ever on the '-' it finds.
TEST(OpenCvYamlCheck, RefusesADocumentThatDoesNotStartAtColumnZero) {
  for (const char* text : {" s:]\naS\n-", "%YAML:1.0\n  a: 1\n", "a: 1\n---\n s: 2\nab\n-",
                           "[1, 2]\n", "{a: 1}\nab-x\n"}) {
    EXPECT_THAT([&] { check_yaml_for_opencv("sensor.yaml", text); },
                ::testing::ThrowsMessage<Error>(
                    AllOf(HasSubstr("sensor.yaml"), HasSubstr("starts a YAML document"))))
        << text;
  }
  EXPECT_NO_THROW(check_yaml_for_opencv(
      "s.yaml", "%YAML:1.0\n# comment\n\nT_BS:\n  cols: 4\n  data: [1, 2,\n    3]\n- x\n"));
}

}  // namespace
}  // namespace stillslam
