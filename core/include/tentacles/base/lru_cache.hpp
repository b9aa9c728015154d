// A small thread-safe cache of the most recently used values by key, for results that are costly
// to rebuild and shared read-only (zone tables across tuning evaluations).
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace tentacles {

template <typename T>
class LruCache {
 public:
  explicit LruCache(std::size_t capacity) : capacity_(capacity) {}

  // The value cached under `key`, else make() (called under the lock: one build per key).
  template <typename Make>
  std::shared_ptr<T> get(const std::string& key, Make&& make) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return entries_.front().second;
      }
    entries_.emplace_front(key, make());
    if (entries_.size() > capacity_) entries_.pop_back();
    return entries_.front().second;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<T>>> entries_;  // most recent first
};

}  // namespace tentacles
