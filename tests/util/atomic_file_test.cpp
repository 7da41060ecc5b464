#include "stillslam/util/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t entries_in(const std::filesystem::path& dir) {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++count;
  }
  return count;
}

TEST(WriteFileAtomically, WritesTheContent) {
  const test::TempDir dir;
  const auto file = dir / "out.txt";
  write_file_atomically(file, std::string_view("hello\nworld\n"));
  EXPECT_EQ(read_text(file), "hello\nworld\n");
}

TEST(WriteFileAtomically, ReplacesLongerContentCompletely) {
  const test::TempDir dir;
  const auto file = dir / "out.txt";
  write_file_atomically(file, std::string(10000, 'x'));
  write_file_atomically(file, std::string_view("short"));
  EXPECT_EQ(read_text(file), "short");
}

TEST(WriteFileAtomically, LeavesNoTemporaryFilesBehind) {
  const test::TempDir dir;
  write_file_atomically(dir / "a.txt", std::string_view("a"));
  write_file_atomically(dir / "a.txt", std::string_view("b"));
  write_file_atomically(dir / "b.json", [](std::ostream& out) { out << "{\"streamed\": true}\n"; });
  EXPECT_EQ(entries_in(dir.path()), 2U);
  EXPECT_EQ(read_text(dir / "b.json"), "{\"streamed\": true}\n");
}

TEST(WriteFileAtomically, MissingDirectoryIsAnErrorNamingThePath) {
  const test::TempDir dir;
  const auto file = dir / "missing" / "out.txt";
  try {
    write_file_atomically(file, std::string_view("content"));
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

TEST(WriteFileAtomically, FailingWriterKeepsTheOldFileAndLeavesNoTemporary) {
  const test::TempDir dir;
  const auto file = dir / "out.txt";
  write_file_atomically(file, std::string_view("old"));
  EXPECT_THROW(write_file_atomically(file,
                                     [](std::ostream& out) {
                                       out << "partial";
                                       throw std::runtime_error("writer failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(file), "old");
  EXPECT_EQ(entries_in(dir.path()), 1U);
}

TEST(WriteFileAtomically, TargetThatIsADirectoryIsAnErrorNamingIt) {
  const test::TempDir dir;
  const auto target = dir / "occupied";
  std::filesystem::create_directory(target);
  try {
    write_file_atomically(target, std::string_view("content"));
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(target.string()), std::string::npos);
  }
  EXPECT_EQ(entries_in(dir.path()), 1U);  // the temporary was removed
}

}  // namespace
}  // namespace stillslam
