#include "engine/core/error.h"

#include <gtest/gtest.h>

#include <string>

namespace pomeseg::core {
namespace {

TEST(InputError, NamesTheSubjectOnOneLine) {
  const InputError e("scan.pcd", "truncated:\nexpected 12 bytes\r\nfound 3");
  EXPECT_EQ(std::string(e.what()), "scan.pcd: truncated: expected 12 bytes  found 3");
  EXPECT_EQ(e.subject(), "scan.pcd");
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
}

TEST(InputError, WithoutSubjectIsJustTheReason) {
  const InputError e("", "--size must be WxH");
  EXPECT_EQ(std::string(e.what()), "--size must be WxH");
}

}  // namespace
}  // namespace pomeseg::core
