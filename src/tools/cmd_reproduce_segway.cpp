// `pmpc reproduce segway`: thesis ch. 4 experiments on the planar Segway: Table 4.1 (average
// input norm vs horizon), Fig. 4.2 (converged open-loop solutions at x(0), N = 20), Fig. 4.4
// (forced equilibrium x_d), Fig. 4.5 (cold-started SQP convergence at N = 30) and per-step
// computation times (Table 4.2's columns).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_segway/segway_experiments.h"

namespace {

using namespace pmpc::segway;
constexpr double kPi = 3.14159265358979323846;

/// Table 4.1 of the thesis (average input norm [A]; "–": failed to stabilize).
constexpr const char* kThesisTable41 =
    "| N | 1 | 10 | 20 | 30 | 40 | 50 |\n|---|---|---|---|---|---|---|\n"
    "| CLF-QP | 1.085 | 1.085 | 1.085 | 1.085 | 1.085 | 1.085 |\n"
    "| CLF-0 | 1.085 | 1.085 | 1.085 | 1.085 | 1.085 | 1.085 |\n"
    "| CLF-All | 1.085 | 1.072 | 0.952 | 0.849 | 0.794 | 0.769 |\n"
    "| LLS-N | 1.083 | 0.957 | 0.889 | 0.842 | 0.808 | 0.784 |\n"
    "| LLS-All | 1.083 | 0.956 | 0.887 | 0.839 | 0.805 | 0.782 |\n"
    "| NMPC-0.1 | – | – | 3.232 | 2.435 | 2.036 | 1.783 |\n"
    "| NMPC-1 | – | 3.026 | 2.019 | 1.732 | 1.574 | 1.471 |\n"
    "| NMPC-10 | 0.828 | 0.607 | 0.704 | 0.823 | 0.926 | 1.006 |\n";

std::string fixed3(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v;
  return s.str();
}

void writeTrajectories(const std::string& path, const std::vector<std::string>& names,
                       const std::vector<ClosedLoopResult>& results) {
  std::ofstream out(path);
  out << "controller,t,r,theta,r_dot,theta_dot,u,clf_condition\n";
  for (std::size_t c = 0; c < names.size(); ++c) {
    const ClosedLoopResult& r = results[c];
    for (std::size_t k = 0; k < r.input.size(); ++k) {
      const Vector4& x = r.state[k];
      out << names[c] << ',' << r.time[k] << ',' << x[0] << ',' << x[1] << ',' << x[2] << ','
          << x[3] << ',' << r.input[k] << ',' << r.clfCondition[k] << '\n';
    }
  }
}

int runReproduceSegway(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "reproduce segway",
      "Thesis ch. 4: CLF-QP, CLF-NMPC (CLF-0, CLF-All, LLS-N, LLS-All) and NMPC-beta on a planar "
      "Segway. Writes report.md, CSV files and (with python3-matplotlib) PNG plots.");
  parser.addString("out", "segway_report", "output directory");
  parser.addString("horizons", "1,10,20,30,40,50", "Table 4.1 horizons N (comma separated)");
  parser.addInt("convergence-iterations", 200, "", "Fig. 4.5: maximum SQP iterations");
  parser.addFlag("no-plots", "do not run scripts/plot_segway.py");
  if (!parser.parse(args)) {
    return 0;
  }
  std::vector<int> horizons;
  {
    std::stringstream ss(parser.getString("horizons"));
    std::string item;
    while (std::getline(ss, item, ',')) {
      try {
        horizons.push_back(std::stoi(item));
      } catch (const std::exception&) {
        throw pmpc::cli::UsageError("--horizons: '" + item + "' is not an integer");
      }
      if (horizons.back() < 1 || horizons.back() > 200) {
        throw pmpc::cli::UsageError("--horizons: N must be in [1, 200]");
      }
    }
  }
  const int maxIterations = parser.getInt("convergence-iterations");
  if (maxIterations < 1) {
    throw pmpc::cli::UsageError("--convergence-iterations must be >= 1");
  }
  const std::filesystem::path out(parser.getString("out"));
  std::filesystem::create_directories(out);

  const SegwayParameters model;
  const ClfSettings clfSettings;
  const SegwayClf clf(model, clfSettings);
  const double thetaE = equilibriumPitch(model);
  nlohmann::json summary;
  summary["theta_e_rad"] = thetaE;
  summary["gamma"] = clf.gamma();

  // ---- Table 4.1 --------------------------------------------------------------------------
  ClosedLoopSettings stabilize;
  stabilize.initialState = Vector4(0.0, kPi / 8.0, 0.0, 0.0);
  stabilize.thetaDesired = thetaE;
  std::vector<std::string> names;
  for (const auto& spec : table41Controllers(1)) {
    names.push_back(spec.name);
  }
  std::vector<std::vector<std::string>> table(names.size());
  std::ofstream tableCsv(out / "table_4_1.csv");
  tableCsv << "controller,N,average_input_norm,stabilized,failure\n";
  nlohmann::json tableJson;
  for (int N : horizons) {
    pmpc::cli::progress("reproduce segway", "Table 4.1: N = " + std::to_string(N));
    const auto specs = table41Controllers(N);
    for (std::size_t c = 0; c < specs.size(); ++c) {
      const ClosedLoopResult r = runClosedLoop(clf, specs[c], stabilize);
      table[c].push_back(r.stabilized ? fixed3(r.averageInputNorm) : "–");
      tableCsv << specs[c].name << ',' << N << ',' << r.averageInputNorm << ','
               << (r.stabilized ? 1 : 0) << ",\"" << r.failure << "\"\n";
      tableJson[specs[c].name][std::to_string(N)] =
          r.stabilized ? nlohmann::json(r.averageInputNorm) : nlohmann::json(nullptr);
    }
  }
  summary["table_4_1"] = tableJson;

  // NMPC-beta with the terminal cost read literally as beta V(x_N) (ClfNmpcSettings::
  // terminalCostPerNode = false), for comparison with the per-node units used above.
  std::ostringstream literalTable;
  literalTable << "| N |";
  for (int N : horizons) {
    literalTable << ' ' << N << " |";
  }
  literalTable << "\n|---|";
  for (std::size_t i = 0; i < horizons.size(); ++i) {
    literalTable << "---|";
  }
  literalTable << '\n';
  for (double beta : {0.1, 1.0, 10.0}) {
    pmpc::cli::progress("reproduce segway", "NMPC-beta, literal beta V: beta = " + fixed3(beta));
    ControllerSpec spec = nmpcSpec(ClfNmpcFormulation::NmpcBeta, 1, true, beta);
    literalTable << "| " << spec.name << " (beta V) |";
    for (int N : horizons) {
      spec.nmpc.horizon = N;
      spec.nmpc.terminalCostPerNode = false;
      const ClosedLoopResult r = runClosedLoop(clf, spec, stabilize);
      literalTable << ' ' << (r.stabilized ? fixed3(r.averageInputNorm) : "–") << " |";
    }
    literalTable << '\n';
  }

  // ---- Fig. 4.2: converged open-loop solutions at x_hat = x(0), N = 20 ----------------------
  std::ofstream fig42(out / "fig_4_2_initial_solutions.csv");
  fig42 << "formulation,k,t,u,h_clf,h_lls,V\n";
  std::ostringstream fig42Table;
  fig42Table << "| formulation | SQP iterations | max_k h_CLF(x_k, u_k), k >= 1 | "
                "max_k h_LLS(x_k), k >= 1 | u_0 [A] |\n|---|---|---|---|---|\n";
  nlohmann::json fig42Json;
  for (auto f : {ClfNmpcFormulation::Clf0, ClfNmpcFormulation::ClfAll, ClfNmpcFormulation::LlsN,
                 ClfNmpcFormulation::LlsAll}) {
    const ControllerSpec spec = nmpcSpec(f, 20, true);
    pmpc::cli::progress("reproduce segway", "Fig. 4.2: " + spec.name);
    const PredictedSolution sol =
        solvePredictedSolution(clf, spec.nmpc, stabilize.initialState, thetaE);
    if (!sol.converged) {
      throw std::runtime_error("Fig. 4.2: " + spec.name + " did not converge: " + sol.failure);
    }
    double worstClf = -1e300, worstLls = -1e300;
    for (std::size_t k = 0; k < sol.levelSet.size(); ++k) {
      const bool hasInput = k < sol.input.size();
      fig42 << spec.name << ',' << k << ',' << k * spec.nmpc.dt << ','
            << (hasInput ? std::to_string(sol.input[k]) : "") << ','
            << (hasInput ? std::to_string(sol.clfCondition[k]) : "") << ',' << sol.levelSet[k]
            << ',' << sol.lyapunovValue[k] << '\n';
      if (k >= 1) {
        worstLls = std::max(worstLls, sol.levelSet[k]);
        if (hasInput) {
          worstClf = std::max(worstClf, sol.clfCondition[k]);
        }
      }
    }
    fig42Table << "| " << spec.name << " | " << sol.iterations << " | " << worstClf << " | "
               << worstLls << " | " << fixed3(sol.input.front()) << " |\n";
    fig42Json[spec.name] = {{"iterations", sol.iterations},
                            {"max_h_clf_k_ge_1", worstClf},
                            {"max_h_lls_k_ge_1", worstLls}};
  }
  fig42.close();
  summary["fig_4_2_n20"] = fig42Json;

  // ---- Fig. 4.3 / 4.4 trajectories and computation times at N = 30 -------------------------
  ClosedLoopSettings forced = stabilize;
  forced.initialState = Vector4(0.0, thetaE, 0.0, 0.0);
  forced.thetaDesired = kPi / 8.0;
  std::vector<ClosedLoopResult> toEquilibrium, toForced;
  std::vector<ControllerSpec> specs30 = table41Controllers(30);
  std::ostringstream timingTable;
  timingTable << "| controller | mean [ms] | median [ms] | p99 [ms] | max [ms] | avg |u| (x(0) = "
                 "[0, pi/8, 0, 0]) |\n|---|---|---|---|---|---|\n";
  nlohmann::json timingJson;
  for (const auto& spec : specs30) {
    pmpc::cli::progress("reproduce segway", "N = 30 trajectories: " + spec.name);
    toEquilibrium.push_back(runClosedLoop(clf, spec, stabilize));
    toForced.push_back(runClosedLoop(clf, spec, forced));
    const pmpc::cli::TimingStats stats = pmpc::cli::summarizeTimings(toEquilibrium.back().stepMs);
    timingJson[spec.name] = pmpc::cli::toJson(stats);
    timingTable << "| " << spec.name << " | " << fixed3(stats.meanMs) << " | "
                << fixed3(stats.medianMs) << " | " << fixed3(stats.p99Ms) << " | "
                << fixed3(stats.maxMs) << " | " << fixed3(toEquilibrium.back().averageInputNorm)
                << " |\n";
  }
  summary["step_time_n30"] = timingJson;
  writeTrajectories((out / "fig_4_3_stabilize.csv").string(), names, toEquilibrium);
  writeTrajectories((out / "fig_4_4_forced.csv").string(), names, toForced);
  std::ostringstream forcedTable;
  forcedTable << "| controller | theta(2 s) [rad] | |theta(2 s) - pi/8| [rad] | avg |u| |\n"
                 "|---|---|---|---|\n";
  for (std::size_t c = 0; c < names.size(); ++c) {
    const double th = toForced[c].state.back()[1];
    forcedTable << "| " << names[c] << " | " << fixed3(th) << " | "
                << fixed3(std::abs(th - kPi / 8.0)) << " | " << fixed3(toForced[c].averageInputNorm)
                << " |\n";
  }

  // ---- Fig. 4.5 convergence ----------------------------------------------------------------
  std::ofstream convCsv(out / "fig_4_5_convergence.csv");
  convCsv << "formulation,iteration,step_norm,constraint_violation_l1,lagrangian_gradient_l1,"
             "cost,qp_success\n";
  std::vector<ControllerSpec> convSpecs;
  for (auto f : {ClfNmpcFormulation::Clf0, ClfNmpcFormulation::ClfAll, ClfNmpcFormulation::LlsN,
                 ClfNmpcFormulation::LlsAll}) {
    convSpecs.push_back(nmpcSpec(f, 30, true));
  }
  convSpecs.push_back(nmpcSpec(ClfNmpcFormulation::LlsN, 30, false));
  convSpecs.push_back(nmpcSpec(ClfNmpcFormulation::LlsAll, 30, false));
  for (double beta : {0.1, 1.0, 10.0}) {
    convSpecs.push_back(nmpcSpec(ClfNmpcFormulation::NmpcBeta, 30, true, beta));
  }
  std::ostringstream convTable;
  convTable << "| formulation | iterations | final ||c||_1 | final ||grad L||_1 | outcome |\n"
               "|---|---|---|---|---|\n";
  nlohmann::json convJson;
  for (const auto& spec : convSpecs) {
    pmpc::cli::progress("reproduce segway", "Fig. 4.5: " + spec.name);
    const auto samples =
        runConvergenceStudy(clf, spec.nmpc, stabilize.initialState, thetaE, maxIterations);
    for (const auto& s : samples) {
      convCsv << spec.name << ',' << s.iteration << ',' << s.stepNorm << ','
              << s.metrics.constraintViolation << ',' << s.metrics.lagrangianGradient << ','
              << s.metrics.cost << ',' << (s.qpSuccess ? 1 : 0) << '\n';
    }
    const auto& last = samples.back();
    const bool converged = last.qpSuccess && last.metrics.constraintViolation <= 1e-6 &&
                           static_cast<int>(samples.size()) < maxIterations;
    const std::string outcome =
        !last.qpSuccess ? "QP failed" : (converged ? "converged" : "iteration limit");
    convTable << "| " << spec.name << " | " << samples.size() << " | "
              << last.metrics.constraintViolation << " | " << last.metrics.lagrangianGradient
              << " | " << outcome << " |\n";
    convJson[spec.name] = {{"iterations", samples.size()}, {"outcome", outcome}};
  }
  summary["convergence_n30"] = convJson;

  // ---- Report ------------------------------------------------------------------------------
  std::ofstream md(out / "report.md");
  md << "# Segway CLF-NMPC (thesis ch. 4) — reproduction\n\n";
  md << "Model: planar Segway, theta_e = " << thetaE
     << " rad; forward Euler dt = 0.01 s in the "
        "NMPC, RK4 (10 substeps) in the simulation; |u| <= 20 A hard. CLF: y = theta, A = [0 1; -"
     << clfSettings.kp << " -" << clfSettings.kd << "], Q = " << clfSettings.Q(0, 0)
     << " I, gamma = " << clf.gamma() << " 1/s. Slack penalty z = Z = " << SlackPenalty{}.linear
     << ". One SQP iteration (one QP) per 10 ms control step.\n\n";
  md << "## Table 4.1: average input norm [A], x(0) = [0, pi/8, 0, 0] -> x_e, 2 s\n\n| N |";
  for (int N : horizons) {
    md << ' ' << N << " |";
  }
  md << "\n|---|";
  for (std::size_t i = 0; i < horizons.size(); ++i) {
    md << "---|";
  }
  md << '\n';
  for (std::size_t c = 0; c < names.size(); ++c) {
    md << "| " << names[c] << " |";
    for (const auto& cell : table[c]) {
      md << ' ' << cell << " |";
    }
    md << '\n';
  }
  md << "\n\"–\": not stabilized: V(x(2 s)) > " << stabilize.rateMargin
     << " V(x(0)) exp(-gamma 2 s) (slower than the CLF's guaranteed rate), fell over, or QP "
        "failure; details in table_4_1.csv. NMPC-beta's terminal cost is beta V(x_N) / dt "
        "(V in the units of the node sum of eta'Q eta, experiments/segway/README.md).\n\n"
     << "Thesis Table 4.1 (its CLF gains, Q, slack weights and motor constant are not "
        "published):\n\n"
     << kThesisTable41 << '\n'
     << "NMPC-beta with the terminal cost read literally as beta V(x_N):\n\n"
     << literalTable.str() << '\n';
  md << "## Fig. 4.2: converged open-loop solutions at x_hat = [0, pi/8, 0, 0], N = 20\n\n"
     << "Predicted inputs, h_CLF = V_dot + alpha_3 (4.15) and h_LLS = V(x_k) - V(x_hat) "
        "exp(-gamma k dt) (4.16) along the horizon (<= 0: the bound holds); "
        "fig_4_2_initial_solutions.csv, fig_4_2.png.\n\n"
     << fig42Table.str() << '\n';
  md << "## Fig. 4.3 / 4.4 (N = 30)\n\nTrajectories: fig_4_3_stabilize.csv, fig_4_4_forced.csv "
        "(plots fig_4_3.png, fig_4_4.png). Forced equilibrium x_d = [0, pi/8, 0, 0] from x_e:\n\n"
     << forcedTable.str() << '\n';
  md << "## Fig. 4.5: cold-started SQP at N = 30, x_hat = [0, pi/8, 0, 0]\n\n"
     << convTable.str() << "\nPer-iteration data: fig_4_5_convergence.csv (fig_4_5.png).\n\n";
  md << "## Computation time per control step (N = 30, this machine)\n\n" << timingTable.str();
  md.close();
  tableCsv.close();  // flushed before the plotting script reads them
  convCsv.close();

  if (!parser.getFlag("no-plots")) {
    const std::string script = std::string(pmpc::paths::kSourceDir) + "/scripts/plot_segway.py";
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out.string() + "' 1>&2";
    const int rc = std::system(cmd.c_str());
    summary["plots"] = rc == 0;
    if (rc != 0) {
      pmpc::cli::progress("reproduce segway", "plotting failed (python3-matplotlib missing?)");
    }
  }
  summary["report"] = (out / "report.md").string();
  pmpc::cli::printResult(summary);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("reproduce segway", "thesis ch. 4: CLF-NMPC on a planar Segway",
                      runReproduceSegway);
