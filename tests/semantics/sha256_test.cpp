#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "stillslam/semantics/sha256.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

TEST(Sha256, MatchesTheFips180Examples) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a': many blocks, and padding that spills into an extra block.
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, OfAFileEqualsOfItsBytes) {
  test::TempDir dir;
  const std::string content(70000, 'x');  // more than one read buffer
  std::ofstream(dir / "file.bin", std::ios::binary) << content;
  EXPECT_EQ(sha256_hex_of_file(dir / "file.bin"), sha256_hex(content));
  EXPECT_THROW(sha256_hex_of_file(dir / "absent.bin"), Error);
}

}  // namespace
}  // namespace stillslam
