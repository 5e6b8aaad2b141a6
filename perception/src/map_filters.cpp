#include "pmpc_perception/map_filters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pmpc::perception {

int inpaintWithBorderMinimum(Layer& height) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  std::vector<int> holeLabel(static_cast<std::size_t>(rows) * cols, -1);
  std::vector<int> stack;
  std::vector<int> holeCells;
  int filled = 0;
  int label = 0;
  for (int start = 0; start < rows * cols; ++start) {
    if (std::isfinite(height.data()[start]) || holeLabel[start] >= 0) {
      continue;
    }
    // Flood-fill one 4-connected hole, tracking the minimum valid height on its 8-border.
    float borderMin = std::numeric_limits<float>::infinity();
    holeCells.clear();
    stack.assign(1, start);
    holeLabel[start] = label;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      holeCells.push_back(k);
      const int i = k / cols;
      const int j = k % cols;
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int ni = i + di;
          const int nj = j + dj;
          if ((di == 0 && dj == 0) || ni < 0 || ni >= rows || nj < 0 || nj >= cols) {
            continue;
          }
          const int n = ni * cols + nj;
          const float h = height.data()[n];
          if (std::isfinite(h)) {
            borderMin = std::min(borderMin, h);
          } else if ((di == 0 || dj == 0) && holeLabel[n] < 0) {
            holeLabel[n] = label;
            stack.push_back(n);
          }
        }
      }
    }
    ++label;
    if (std::isfinite(borderMin)) {
      for (const int k : holeCells) {
        height.data()[k] = borderMin;
      }
      filled += static_cast<int>(holeCells.size());
    }
  }
  return filled;
}

namespace {
inline void sortPair(float& a, float& b) {
  const float lo = std::min(a, b);
  b = std::max(a, b);
  a = lo;
}
/// Median of 9 values by the classic 19 compare-exchange network (no branches, no NaN allowed).
inline float medianOf9(float* p) {
  sortPair(p[1], p[2]);
  sortPair(p[4], p[5]);
  sortPair(p[7], p[8]);
  sortPair(p[0], p[1]);
  sortPair(p[3], p[4]);
  sortPair(p[6], p[7]);
  sortPair(p[1], p[2]);
  sortPair(p[4], p[5]);
  sortPair(p[7], p[8]);
  sortPair(p[0], p[3]);
  sortPair(p[5], p[8]);
  sortPair(p[4], p[7]);
  sortPair(p[3], p[6]);
  sortPair(p[1], p[4]);
  sortPair(p[2], p[5]);
  sortPair(p[4], p[7]);
  sortPair(p[4], p[2]);
  sortPair(p[6], p[4]);
  sortPair(p[4], p[2]);
  return p[4];
}
}  // namespace

void medianFilter3x3(const Layer& in, Layer& out) {
  const int rows = static_cast<int>(in.rows());
  const int cols = static_cast<int>(in.cols());
  out.resize(rows, cols);
  float window[9];
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      int n = 0;
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          // Replicated border: a slope keeps its inclination up to the map edge.
          const float h = in(std::clamp(i + di, 0, rows - 1), std::clamp(j + dj, 0, cols - 1));
          if (std::isfinite(h)) {
            window[n++] = h;
          }
        }
      }
      if (n == 9) {
        out(i, j) = medianOf9(window);
        continue;
      }
      if (n == 0) {
        out(i, j) = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      // Median of an even count (NaN cells in the window): mean of the two middle values.
      std::nth_element(window, window + n / 2, window + n);
      float median = window[n / 2];
      if (n % 2 == 0) {
        median = 0.5F * (median + *std::max_element(window, window + n / 2));
      }
      out(i, j) = median;
    }
  }
}

namespace {
/// Median of the cell and its two neighbours along one axis (NaN neighbours replaced by the cell).
inline float medianOf3(float a, float centre, float b) {
  a = std::isfinite(a) ? a : centre;
  b = std::isfinite(b) ? b : centre;
  return std::max(std::min(a, b), std::min(std::max(a, b), centre));
}
}  // namespace

void structurePreservingMedian3x3(const Layer& in, Layer& out) {
  medianFilter3x3(in, out);
  const int rows = static_cast<int>(in.rows());
  const int cols = static_cast<int>(in.cols());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto at = [&](int i, int j) { return i < 0 || i >= rows || j < 0 || j >= cols ? nan : in(i, j); };
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const float c = in(i, j);
      const float m = out(i, j);
      if (!std::isfinite(c) || !(m != c)) {
        continue;
      }
      const float alongX = medianOf3(at(i - 1, j), c, at(i + 1, j));
      const float alongY = medianOf3(at(i, j - 1), c, at(i, j + 1));
      out(i, j) = m > c ? std::max(c, std::min(m, std::min(alongX, alongY)))
                        : std::min(c, std::max(m, std::max(alongX, alongY)));
    }
  }
}

}  // namespace pmpc::perception

namespace pmpc::perception {

void inflateNonSteppable(const Layer& height, const Layer& steppability, float verticalMargin,
                         Layer& out) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  out = height;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (!std::isfinite(height(i, j))) {
        continue;
      }
      float h = height(i, j);
      for (int ni = std::max(0, i - 1); ni <= std::min(rows - 1, i + 1); ++ni) {
        for (int nj = std::max(0, j - 1); nj <= std::min(cols - 1, j + 1); ++nj) {
          const float hn = height(ni, nj);
          if (steppability(ni, nj) < 0.5F && std::isfinite(hn)) {
            h = std::max(h, hn + verticalMargin);
          }
        }
      }
      out(i, j) = h;
    }
  }
}

}  // namespace pmpc::perception
