#pragma once

#include <memory>
#include <vector>

namespace ocs2 {

/// Scratch object of type T private to the calling thread, one per (owner, key): problem terms
/// are const and shared by the solver's worker threads, and their temporaries must neither be
/// shared between threads nor between terms (or row counts) of different sizes, or every call
/// reallocates. Key it by the row count when that changes with the mode
/// (StateInputConstraint::numConstraints): after a thread has seen an (owner, key) pair once,
/// fetching it allocates nothing. A destroyed owner's entry is reused by a new owner at the same
/// address (it is only scratch). Tag separates the call sites of one owner: a solver fetching a
/// linearization for a constraint must not get the object the constraint fetches for itself.
template <typename T, typename Tag>
T& threadScratch(const void* owner, int key = 0) {
  struct Entry {
    const void* owner;
    int key;
    std::unique_ptr<T> value;
  };
  thread_local std::vector<Entry> entries;
  for (Entry& e : entries) {
    if (e.owner == owner && e.key == key) {
      return *e.value;
    }
  }
  entries.push_back(Entry{owner, key, std::make_unique<T>()});
  return *entries.back().value;
}

}  // namespace ocs2
