// Equality projection (6.33)-(6.35) end to end: random stage-wise equalities g + Dx dx + Du du = 0
// are eliminated, the projected QP solved by the Riccati recursion and the inputs expanded; the
// reference imposes the same equalities as rows of one sparse KKT system (UMFPACK).
#include <gtest/gtest.h>

#include <random>

#include "kkt_reference.h"
#include "ocs2_core/qp/node_lq_model.h"
#include "ocs2_core/qp/random_ocp_qp.h"
#include "ocs2_core/qp/riccati_solver.h"

using namespace ocs2;

namespace {

struct ProjectedCase {
  int N, nx, nu, m;
};

}  // namespace

TEST(ProjectedQp, EqualitiesEliminatedByProjectionMatchSparseKkt) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const ProjectedCase c :
       {ProjectedCase{12, 6, 4, 2}, ProjectedCase{8, 48, 24, 12}, ProjectedCase{6, 5, 3, 3}}) {
    OcpQp full = makeRandomOcpQp(OcpQpDims::uniform(c.N, c.nx, c.nu), rng);
    std::vector<NodeLqModel> nodes(c.N + 1);
    // Reference: the equalities as (active) rows of the full problem.
    OcpQp withRows = full;
    std::vector<std::vector<int>> active(c.N + 1);
    for (int k = 0; k <= c.N; ++k) {
      const OcpQpStage& st = full.stages[k];
      NodeLqModel& node = nodes[k];
      const int nu = static_cast<int>(st.R.rows());
      nodeModelFromStage(st, node);
      node.equalities.setZero(k < c.N ? c.m : 0, c.nx, nu);
      for (int i = 0; i < node.equalities.dfdx.size(); ++i)
        node.equalities.dfdx.data()[i] = U(rng);
      for (int i = 0; i < node.equalities.dfdu.size(); ++i)
        node.equalities.dfdu.data()[i] = U(rng);
      for (int i = 0; i < node.equalities.f.size(); ++i)
        node.equalities.f[i] = U(rng);
      withRows.stages[k].Cx = node.equalities.dfdx;
      withRows.stages[k].Cu = node.equalities.dfdu;
      withRows.stages[k].c = node.equalities.f;
      for (int i = 0; i < node.equalities.f.size(); ++i)
        active[k].push_back(i);
    }
    OcpQpDims dims = OcpQpDims::uniform(c.N, c.nx, c.nu - c.m);
    dims.nu[c.N] = 0;
    OcpQp qp;
    qp.resize(dims);
    qp.x0 = full.x0;
    for (int k = 0; k <= c.N; ++k) {
      if (k < c.N) {
        ASSERT_TRUE(computeEqualityProjection(nodes[k].equalities, nodes[k].projectionWorkspace,
                                              nodes[k].projection));
      }
      assembleQpStage(nodes[k], k == c.N, qp.stages[k]);
    }
    RiccatiSolver riccati(dims);
    OcpQpSolution sol;
    sol.resize(dims);
    ASSERT_TRUE(riccati.solve(qp, sol).success);
    const OcpQpSolution ref = test::solveKktWithUmfpack(withRows, active);
    double errX = 0.0, errU = 0.0, errLambda = 0.0, errGain = 0.0;
    for (int k = 0; k <= c.N; ++k) {
      errX = std::max(errX, (sol.x[k] - ref.x[k]).lpNorm<Eigen::Infinity>());
      errLambda = std::max(errLambda, (sol.lambda[k] - ref.lambda[k]).lpNorm<Eigen::Infinity>());
      if (k < c.N) {
        vector_t du;
        expandProjectedInput(nodes[k], sol.x[k], sol.u[k], du);
        errU = std::max(errU, (du - ref.u[k]).lpNorm<Eigen::Infinity>());
        // The expanded feedback gain keeps the linearized equality satisfied: D_u K = -D_x.
        matrix_t K;
        expandProjectedGain(nodes[k], riccati.gain(k), K);
        const auto& g = nodes[k].equalities;
        errGain = std::max(errGain, (g.dfdu * K + g.dfdx).lpNorm<Eigen::Infinity>());
      }
    }
    EXPECT_LT(errX, 1e-8) << "nx " << c.nx;
    EXPECT_LT(errU, 1e-8) << "nx " << c.nx;
    EXPECT_LT(errLambda, 1e-8) << "nx " << c.nx;
    EXPECT_LT(errGain, 1e-10) << "nx " << c.nx;
  }
}
