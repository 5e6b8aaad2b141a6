#pragma once

#include <memory>
#include <vector>

namespace pmpc::locomotion {

/// Scratch of type T owned by (calling thread, `owner`, `rows`): const terms evaluated by
/// several worker threads keep their buffers sized per term and row count (which changes with
/// the mode) instead of sharing one thread_local that would reallocate whenever the size
/// changes. Created on first use per thread, term and row count; no allocation afterwards.
template <class T>
T& instanceScratch(const void* owner, int rows = 0) {
  struct Entry {
    const void* owner;
    int rows;
    std::unique_ptr<T> scratch;
  };
  thread_local std::vector<Entry> table;
  for (auto& entry : table) {
    if (entry.owner == owner && entry.rows == rows)
      return *entry.scratch;
  }
  table.push_back(Entry{owner, rows, std::make_unique<T>()});
  return *table.back().scratch;
}

}  // namespace pmpc::locomotion
