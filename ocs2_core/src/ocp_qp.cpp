#include "ocs2_core/qp/ocp_qp.h"

#include <algorithm>
#include <stdexcept>

namespace ocs2 {

OcpQpDims OcpQpDims::uniform(int N, int nx, int nu, int nc) {
  if (N < 1 || nx < 1 || nu < 0 || nc < 0) {
    throw std::invalid_argument("OcpQpDims: need N >= 1, nx >= 1, nu >= 0, nc >= 0");
  }
  OcpQpDims dims;
  dims.nx.assign(N + 1, nx);
  dims.nu.assign(N + 1, nu);
  dims.nu[N] = 0;
  dims.nc.assign(N + 1, nc);
  return dims;
}

void OcpQp::resize(const OcpQpDims& dims) {
  const int N = dims.horizon();
  stages.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = stages[k];
    const int nx = dims.nx[k];
    const int nu = dims.nu[k];
    const int nxNext = k < N ? dims.nx[k + 1] : 0;
    s.A.setZero(nxNext, nx);
    s.B.setZero(nxNext, nu);
    s.b.setZero(nxNext);
    s.Q.setZero(nx, nx);
    s.R.setZero(nu, nu);
    s.S.setZero(nu, nx);
    s.q.setZero(nx);
    s.r.setZero(nu);
    s.Cx.setZero(dims.nc[k], nx);
    s.Cu.setZero(dims.nc[k], nu);
    s.c.setZero(dims.nc[k]);
  }
  x0.setZero(dims.nx[0]);
}

OcpQpDims OcpQp::dims() const {
  OcpQpDims dims;
  for (const auto& s : stages) {
    dims.nx.push_back(static_cast<int>(s.Q.rows()));
    dims.nu.push_back(static_cast<int>(s.R.rows()));
    dims.nc.push_back(static_cast<int>(s.c.size()));
  }
  return dims;
}

void OcpQpSolution::resize(const OcpQpDims& dims) {
  const int N = dims.horizon();
  x.resize(N + 1);
  u.resize(N + 1);
  lambda.resize(N + 1);
  z.resize(N + 1);
  s.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    x[k].setZero(dims.nx[k]);
    u[k].setZero(dims.nu[k]);
    lambda[k].setZero(dims.nx[k]);
    z[k].setZero(dims.nc[k]);
    s[k].setZero(dims.nc[k]);
  }
}

scalar_t OcpQpKktResidual::max() const {
  return std::max({stationarity, dynamics, inequality, complementarity});
}

OcpQpKktResidual computeKktResidual(const OcpQp& qp, const OcpQpSolution& sol) {
  OcpQpKktResidual res;
  const int N = qp.horizon();
  res.dynamics = (sol.x[0] - qp.x0).lpNorm<Eigen::Infinity>();
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    vector_t gx = st.Q * sol.x[k] + st.q - sol.lambda[k];
    vector_t gu = st.R * sol.u[k] + st.r;
    if (st.S.size() > 0) {
      gx += st.S.transpose() * sol.u[k];
      gu += st.S * sol.x[k];
    }
    if (k < N) {
      gx += st.A.transpose() * sol.lambda[k + 1];
      gu += st.B.transpose() * sol.lambda[k + 1];
      const vector_t defect = st.A * sol.x[k] + st.B * sol.u[k] + st.b - sol.x[k + 1];
      res.dynamics = std::max(res.dynamics, defect.lpNorm<Eigen::Infinity>());
    }
    if (st.c.size() > 0) {
      const bool hasDuals =
          sol.z.size() > static_cast<std::size_t>(k) && sol.z[k].size() == st.c.size();
      const vector_t c = st.Cx * sol.x[k] + st.Cu * sol.u[k] + st.c;
      res.inequality = std::max(res.inequality, (-c).cwiseMax(0.0).maxCoeff());
      if (hasDuals) {
        gx -= st.Cx.transpose() * sol.z[k];
        gu -= st.Cu.transpose() * sol.z[k];
        res.complementarity =
            std::max(res.complementarity, sol.z[k].cwiseProduct(c).lpNorm<Eigen::Infinity>());
        res.complementarity = std::max(res.complementarity, (-sol.z[k]).cwiseMax(0.0).maxCoeff());
      }
    }
    res.stationarity = std::max(res.stationarity, gx.lpNorm<Eigen::Infinity>());
    if (gu.size() > 0) {
      res.stationarity = std::max(res.stationarity, gu.lpNorm<Eigen::Infinity>());
    }
  }
  return res;
}

scalar_t evaluateQpCost(const OcpQp& qp, const OcpQpSolution& sol) {
  scalar_t cost = 0.0;
  for (int k = 0; k <= qp.horizon(); ++k) {
    const OcpQpStage& st = qp.stages[k];
    const vector_t& x = sol.x[k];
    const vector_t& u = sol.u[k];
    cost += 0.5 * x.dot(st.Q * x) + st.q.dot(x);
    if (u.size() > 0) {
      cost += 0.5 * u.dot(st.R * u) + u.dot(st.S * x) + st.r.dot(u);
    }
  }
  return cost;
}

}  // namespace ocs2
