#include "engine/core/memory_ceiling.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace pomeseg::core {
namespace {

TEST(ByteSize, ParsesWhatPeopleWrite) {
  EXPECT_EQ(parseByteSize("0"), 0U);
  EXPECT_EQ(parseByteSize("2000000000"), 2'000'000'000U);
  EXPECT_EQ(parseByteSize("512M"), 512U << 20U);
  EXPECT_EQ(parseByteSize("8G"), 8ULL << 30U);
  EXPECT_EQ(parseByteSize("8 GiB"), 8ULL << 30U);
  EXPECT_EQ(parseByteSize("1.5g"), 3ULL << 29U);
  EXPECT_EQ(parseByteSize("64kb"), 64U << 10U);
  EXPECT_EQ(parseByteSize("2T"), 2ULL << 40U);
  for (const char* bad : {"", "G", "-1G", "12Q", "nan", "inf", "1e9", "0x10", "1G2", "99999999999T"}) {
    EXPECT_FALSE(parseByteSize(bad).has_value()) << bad;
  }
}

TEST(ByteSize, FormatsForPeople) {
  EXPECT_EQ(formatBytes(512), "512 B");
  EXPECT_EQ(formatBytes(12U << 10U), "12.0 KiB");
  EXPECT_EQ(formatBytes(591U << 20U), "591 MiB");
  EXPECT_EQ(formatBytes(3ULL << 29U), "1.5 GiB");
}

TEST(MemoryCeiling, TheOptionWinsOverTheEnvironmentWhichWinsOverTheMachine) {
  ::unsetenv("POMESEG_MEMORY_LIMIT");
  const MemoryCeiling automatic = memoryCeiling();
  EXPECT_GT(automatic.bytes, 64U << 20U);
  EXPECT_NE(automatic.source.find("80 %"), std::string::npos) << automatic.source;
  EXPECT_NE(automatic.source.find("--memory-limit"), std::string::npos) << automatic.source;
  ::setenv("POMESEG_MEMORY_LIMIT", "3G", 1);
  EXPECT_EQ(memoryCeiling().bytes, 3ULL << 30U);
  EXPECT_EQ(memoryCeiling().source, "POMESEG_MEMORY_LIMIT=3G");
  ::setenv("POMESEG_MEMORY_LIMIT", "lots", 1);  // not a size: the machine's
  EXPECT_EQ(memoryCeiling().bytes, automatic.bytes);
  setMemoryCeiling(1U << 30U, "--memory-limit 1G");
  EXPECT_EQ(memoryCeiling().bytes, 1U << 30U);
  EXPECT_EQ(memoryCeiling().source, "--memory-limit 1G");
  ::unsetenv("POMESEG_MEMORY_LIMIT");
  EXPECT_GT(residentBytes(), 1U << 20U);
}

}  // namespace
}  // namespace pomeseg::core
