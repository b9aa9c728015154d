// The LRU cache (base/lru_cache.hpp): one build per key, the least recently used dropped, and
// one build per key under concurrent calls.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "tentacles/base/lru_cache.hpp"

using namespace tentacles;

TEST(LruCache, KeepsTheMostRecentlyUsedAndBuildsEachKeyOnce) {
  LruCache<int> cache(2);
  int builds = 0;
  auto make = [&](int v) {
    return [&builds, v] {
      ++builds;
      return std::make_shared<int>(v);
    };
  };
  const auto a = cache.get("a", make(1));
  EXPECT_EQ(*cache.get("a", make(99)), 1);  // cached: not built again
  cache.get("b", make(2));
  cache.get("a", make(99));  // a is now the most recent
  cache.get("c", make(3));   // drops b, the least recent
  EXPECT_EQ(builds, 3);
  EXPECT_EQ(*cache.get("a", make(99)), 1);
  EXPECT_EQ(*cache.get("b", make(4)), 4);  // rebuilt
  EXPECT_EQ(builds, 4);
  EXPECT_EQ(*a, 1);  // a value handed out outlives its entry
}

TEST(LruCache, ConcurrentCallsBuildAKeyOnce) {
  LruCache<int> cache(4);
  std::atomic<int> builds{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&] {
      for (int i = 0; i < 100; ++i)
        cache.get("k", [&] {
          ++builds;
          return std::make_shared<int>(7);
        });
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(builds.load(), 1);
}
