#pragma once

#include <cstddef>
#include <new>
#include <vector>

#include <Eigen/Core>

namespace ocs2 {

/// Allocator of cache-line (64-byte) aligned storage: Eigen's own heap alignment follows the
/// baseline instruction set (16 bytes), so most of its matrices start mid-line and every AVX-512
/// load of a column splits two cache lines.
template <typename T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::size_t kAlignment = 64;
  CacheLineAllocator() = default;
  template <typename U>
  explicit CacheLineAllocator(const CacheLineAllocator<U>& /*other*/) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kAlignment)));
  }
  void deallocate(T* p, std::size_t /*n*/) { ::operator delete(p, std::align_val_t(kAlignment)); }
  template <typename U>
  bool operator==(const CacheLineAllocator<U>& /*other*/) const {
    return true;
  }
  template <typename U>
  bool operator!=(const CacheLineAllocator<U>& /*other*/) const {
    return false;
  }
};

using MatrixMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

/// Column-major matrices laid out one after the other in one cache-line aligned buffer, each
/// column starting on a cache line (leading dimension rounded up to 8 doubles). The recursions
/// that use it stream stage after stage through one contiguous block of memory. Copyable (the
/// layout is stored as offsets).
class AlignedWorkspace {
 public:
  /// Drops all matrices.
  void clear() {
    buffer_.clear();
    slots_.clear();
  }
  /// Reserves a rows x cols matrix (zero-filled once the layout is final); returns its index.
  int add(int rows, int cols) {
    const int ld = (rows + 7) / 8 * 8;
    slots_.push_back({static_cast<long>(buffer_.size()), rows, cols, ld > 0 ? ld : 8});
    buffer_.resize(buffer_.size() + static_cast<std::size_t>(slots_.back().ld) *
                                        static_cast<std::size_t>(cols > 0 ? cols : 1),
                   0.0);
    return static_cast<int>(slots_.size()) - 1;
  }
  MatrixMap operator[](int i) {
    const Slot& s = slots_[static_cast<std::size_t>(i)];
    return MatrixMap(buffer_.data() + s.offset, s.rows, s.cols, Eigen::OuterStride<>(s.ld));
  }
  ConstMatrixMap operator[](int i) const {
    const Slot& s = slots_[static_cast<std::size_t>(i)];
    return ConstMatrixMap(buffer_.data() + s.offset, s.rows, s.cols, Eigen::OuterStride<>(s.ld));
  }

 private:
  struct Slot {
    long offset;
    int rows, cols, ld;
  };
  std::vector<double, CacheLineAllocator<double>> buffer_;
  std::vector<Slot> slots_;
};

}  // namespace ocs2
