// The bounded summaries a long run keeps (sample_log.hpp): exact while short, evenly thinned
// and capped once long, with counts, means and maxima exact throughout.
#include <gtest/gtest.h>

#include "sample_log.hpp"

namespace {

TEST(Thinned, ExactWhileShortCappedAndEvenWhenLong) {
  host::Thinned<int> t(8);
  for (int i = 0; i < 7; ++i) t.push(i);
  ASSERT_EQ(t.items().size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(t.items()[static_cast<size_t>(i)], i);
  for (int i = 7; i < 100000; ++i) t.push(i);
  EXPECT_EQ(t.seen(), 100000u);
  EXPECT_LT(t.items().size(), 8u);
  EXPECT_GE(t.items().size(), 4u);
  EXPECT_EQ(t.items().front(), 0);
  const int stride = t.items()[1] - t.items()[0];
  for (size_t k = 1; k < t.items().size(); ++k) EXPECT_EQ(t.items()[k] - t.items()[k - 1], stride) << "evenly spaced";
  EXPECT_GT(t.items().back(), 100000 - 2 * stride) << "the subsample reaches the end of the stream";
}

TEST(StreamStat, CountMeanMaxExactMedianClose) {
  host::StreamStat s;
  for (int i = 0; i < 1001; ++i) s.add(i);
  auto st = s.stat();
  EXPECT_EQ(st.n, 1001);
  EXPECT_DOUBLE_EQ(st.mean, 500);
  EXPECT_DOUBLE_EQ(st.max, 1000);
  EXPECT_DOUBLE_EQ(st.median, 500) << "exact below the subsample's size";
  for (int i = 1001; i < 200001; ++i) s.add(i % 1000);
  st = s.stat();
  EXPECT_EQ(st.n, 200001);
  EXPECT_NEAR(st.mean, (1001 * 500.0 + 199000 * 499.5) / 200001, 1e-6);
  EXPECT_DOUBLE_EQ(st.max, 1000);
  EXPECT_NEAR(st.median, 500, 25) << "over an even subsample";
}

}  // namespace
