// base/memory_limit: --max-memory sizes, the one-line check before an allocation, the stage.
#include <gtest/gtest.h>

#include "base/error.hpp"
#include "base/memory_limit.hpp"

using namespace fracfsi;

TEST(ParseBytes, SuffixesArePowersOf1024) {
  EXPECT_EQ(parse_bytes("max-memory", "4G"), std::int64_t(4) << 30);
  EXPECT_EQ(parse_bytes("max-memory", "512M"), std::int64_t(512) << 20);
  EXPECT_EQ(parse_bytes("max-memory", "100k"), 102400);
  EXPECT_EQ(parse_bytes("max-memory", "2GiB"), std::int64_t(2) << 30);
  EXPECT_EQ(parse_bytes("max-memory", "1.5K"), 1536);
  EXPECT_EQ(parse_bytes("max-memory", "1e9"), 1000000000);
  EXPECT_EQ(parse_bytes("max-memory", "1T"), std::int64_t(1) << 40);
}

TEST(ParseBytes, RejectsWhatIsNotASize) {
  for (const char* bad : {"", "G", "lots", "0", "-1G", "4X", "0.5", "1e30", "nan", "4GG"}) {
    try {
      parse_bytes("max-memory", bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos) << e.what();
    }
  }
}

TEST(RequireMemory, NamesTheEstimateTheLimitItsSourceAndTheOption) {
  set_memory_limit(std::int64_t(1) << 20, "--max-memory");
  EXPECT_NO_THROW(require_memory(1000, "a small thing", "raise --max-memory"));
  try {
    require_memory(3.0 * (1 << 30), "the box of 1,1 cells", "give fewer --cells");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* w : {"the box of 1,1 cells", "3.0 GiB", "1.0 MiB", "(--max-memory)", "give fewer --cells"})
      EXPECT_NE(m.find(w), std::string::npos) << w << " not in: " << m;
  }
  EXPECT_THROW(require_memory(1e30, "absurd", "x"), InputError);  // beyond int64: still a clean error
  set_memory_limit(0, "");
  EXPECT_NE(memory_limit().source, "--max-memory");
}

TEST(Stage, IsRemembered) {
  set_stage("pass 3: refine");
  EXPECT_EQ(current_stage(), "pass 3: refine");
  set_stage("");
}
