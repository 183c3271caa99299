#pragma once
// Levenberg-Marquardt on a sum of squared scalar residuals, sum_i w_i r_i(p)^2, with an analytic
// Jacobian row per residual. Header-only template: the 12-constant fit and the 15-parameter joint
// fit share it, and fixed sizes let the compiler keep the normal equations in registers.
//
// Marquardt's scaling (damping lambda * diag(J^T W J)) makes the step independent of the units
// of each constant, which matters here: the cubic and scale columns differ by a factor of ~3.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "calibration/dense_solve.hpp"
#include "calibration/result.hpp"

namespace helmcal::calibration {

template <int N>
struct NormalEquations {
  Eigen::Matrix<double, N, N> jtj = Eigen::Matrix<double, N, N>::Zero();  // J^T W J
  Eigen::Matrix<double, N, 1> jtr = Eigen::Matrix<double, N, 1>::Zero();  // J^T W r
  double weighted_ssr = 0.0;                                               // sum w r^2
  // Unweighted residual statistics, for the learning history.
  double r_min = std::numeric_limits<double>::infinity();
  double r_max = -std::numeric_limits<double>::infinity();
  double r_sum = 0.0;
  double r_sq = 0.0;
  std::size_t n = 0;
};

template <int N>
struct LmOutcome {
  Eigen::Matrix<double, N, 1> params;
  NormalEquations<N> at_solution;
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;
  std::vector<HistoryEntry> history;
};

struct LmSettings {
  int max_iterations = 100;
  double relative_ssr_tolerance = 1e-12;  // stop when an accepted step lowers SSR by less
  double step_tolerance = 1e-12;          // or moves no parameter by more than this (relative)
};

// row(p, i, r, j) fills residual r and its gradient j (d r / d p) of residual i at p.
template <int N, class RowFn>
NormalEquations<N> accumulate_normal_equations(const RowFn& row, std::size_t n,
                                               const Eigen::Matrix<double, N, 1>& p,
                                               const std::vector<double>* weights) {
  NormalEquations<N> ne;
  Eigen::Matrix<double, N, 1> j;
  double r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    row(p, i, r, j);
    const double w = weights ? (*weights)[i] : 1.0;
    ne.jtj.noalias() += (w * j) * j.transpose();
    ne.jtr.noalias() += (w * r) * j;
    ne.weighted_ssr += w * r * r;
    ne.r_min = std::min(ne.r_min, r);
    ne.r_max = std::max(ne.r_max, r);
    ne.r_sum += r;
    ne.r_sq += r * r;
  }
  ne.n = n;
  return ne;
}

template <int N>
HistoryEntry history_entry(int iteration, const NormalEquations<N>& ne) {
  HistoryEntry h;
  h.iteration = iteration;
  if (ne.n == 0) return h;
  const double dn = static_cast<double>(ne.n);
  const double mean = ne.r_sum / dn;
  h.delta_min = ne.r_min;
  h.delta_max = ne.r_max;
  h.delta_std = std::sqrt(std::max(0.0, ne.r_sq / dn - mean * mean));
  h.loss = 0.5 * ne.r_sq / dn;
  return h;
}

// The general form: accumulate(p) returns the normal equations at p. Fits whose residuals come
// in blocks (the vector fit: three per point, one Jacobian block) accumulate them themselves.
template <int N, class AccumulateFn>
LmOutcome<N> levenberg_marquardt_on(const AccumulateFn& accumulate, Eigen::Matrix<double, N, 1> p,
                                    const LmSettings& settings) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  LmOutcome<N> out;
  NormalEquations<N> current = accumulate(p);
  out.history.push_back(history_entry(0, current));
  double lambda = 1e-3;
  out.stop_reason = "iteration cap reached";
  for (int it = 1; it <= settings.max_iterations; ++it) {
    out.iterations = it;
    if (!std::isfinite(current.weighted_ssr)) {
      out.stop_reason = "residuals are not finite";
      break;
    }
    bool accepted = false;
    bool converged = false;
    while (lambda < 1e12) {
      Mat damped = current.jtj;
      damped.diagonal() += lambda * current.jtj.diagonal().cwiseMax(1e-30);
      const Vec step = solve_symmetric(damped, -current.jtr);
      const Vec trial = p + step;
      NormalEquations<N> next = accumulate(trial);
      if (step.allFinite() && std::isfinite(next.weighted_ssr) &&
          next.weighted_ssr <= current.weighted_ssr) {
        const double decrease = current.weighted_ssr - next.weighted_ssr;
        const double largest_move =
            (step.cwiseAbs().array() / (1.0 + trial.cwiseAbs().array())).maxCoeff();
        converged = decrease <= settings.relative_ssr_tolerance * current.weighted_ssr ||
                    largest_move <= settings.step_tolerance;
        p = trial;
        current = next;
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        break;
      }
      // The quadratic model's decrease for this step: 2 s.(-J^T W r) - s^T J^T W J s. Below the
      // tolerance, larger damping only shrinks it further, so every remaining trial (up to 15
      // full passes over the data, the bulk of a refit that starts at its optimum: each Huber
      // reweighting did) would end as this one: at the minimum to rounding.
      const double predicted = -2.0 * step.dot(current.jtr) - step.dot(current.jtj * step);
      if (step.allFinite() && !(predicted > settings.relative_ssr_tolerance * current.weighted_ssr))
        break;
      lambda *= 10.0;
    }
    out.history.push_back(history_entry(it, current));
    if (!accepted) {
      // No step lowers the loss at any damping: we are at the minimum to rounding.
      converged = true;
    }
    if (converged) {
      out.converged = true;
      out.stop_reason = accepted ? "loss stopped decreasing (relative change below 1e-12)"
                                 : "no step lowers the loss: at the minimum to rounding";
      break;
    }
  }
  out.params = p;
  out.at_solution = current;
  return out;
}

template <int N, class RowFn>
LmOutcome<N> levenberg_marquardt(const RowFn& row, std::size_t n, Eigen::Matrix<double, N, 1> p,
                                 const std::vector<double>* weights, const LmSettings& settings) {
  return levenberg_marquardt_on<N>(
      [&](const Eigen::Matrix<double, N, 1>& q) {
        return accumulate_normal_equations<N>(row, n, q, weights);
      },
      std::move(p), settings);
}

}  // namespace helmcal::calibration
