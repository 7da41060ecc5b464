#pragma once
// expect_error(call, words): `call` throws stillslam::Error, and its message contains each word.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "stillslam/util/error.hpp"

namespace stillslam::test {

template <typename Call>
void expect_error(Call call, const std::vector<std::string>& words) {
  try {
    call();
    ADD_FAILURE() << "no Error thrown; expected one containing '" << words.front() << "'";
  } catch (const Error& e) {
    for (const auto& word : words) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(word));
    }
  }
}

}  // namespace stillslam::test
