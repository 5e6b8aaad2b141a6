#pragma once

#include <memory>
#include <utility>
#include <vector>

namespace pmpc::locomotion {

/// Scratch of type T owned by (calling thread, `owner`): const terms evaluated by several worker
/// threads keep their buffers sized per term instead of sharing one thread_local that would
/// reallocate between terms of different row counts. Created on first use per thread and term.
template <class T>
T& instanceScratch(const void* owner) {
  thread_local std::vector<std::pair<const void*, std::unique_ptr<T>>> table;
  for (auto& entry : table) {
    if (entry.first == owner)
      return *entry.second;
  }
  table.emplace_back(owner, std::make_unique<T>());
  return *table.back().second;
}

}  // namespace pmpc::locomotion
