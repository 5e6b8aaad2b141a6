#pragma once

// Recorded OcpQp instances (test/ocs2_core/data): text files with N, x0, then per stage
// A B b Q R S q r Cx Cu c, each matrix as "rows cols" followed by its entries column-major.

#include <fstream>
#include <stdexcept>
#include <string>

#include "ocs2_core/qp/ocp_qp.h"

namespace ocs2::test {

/// Path of a file in test/ocs2_core/data (next to this header).
inline std::string dataFile(const std::string& name) {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind('/')) + "/data/" + name;
}

/// Reads one recorded OcpQp; throws if the file is missing or truncated.
inline OcpQp loadOcpQp(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw std::runtime_error("cannot open " + path);
  }
  int N = 0;
  file >> N;
  auto read = [&](matrix_t& M) {
    int rows = 0, cols = 0;
    file >> rows >> cols;
    M.resize(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i)
        file >> M(i, j);
  };
  matrix_t v;
  OcpQp qp;
  qp.stages.resize(N + 1);
  read(v);
  qp.x0 = v.col(0);
  for (OcpQpStage& s : qp.stages) {
    read(s.A);
    read(s.B);
    read(v);
    s.b = v.col(0);
    read(s.Q);
    read(s.R);
    read(s.S);
    read(v);
    s.q = v.col(0);
    read(v);
    s.r = v.col(0);
    read(s.Cx);
    read(s.Cu);
    read(v);
    s.c = v.col(0);
  }
  if (!file) {
    throw std::runtime_error("truncated OcpQp file " + path);
  }
  return qp;
}

}  // namespace ocs2::test
