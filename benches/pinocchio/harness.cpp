// Pinocchio's side of benches/pinocchio_compare.sh: times one algorithm on one URDF with the
// same plain loop as gait_dyn's `GAIT_DYN_TIME` mode (a tenth of the calls to warm up, then
// `calls` calls) and prints nanoseconds per call.
//
// Usage: harness <urdf> <rnea|aba|crba> <calls> [local|world]
// The state is gait_dyn's bench state: q_i = 0.7 sin(1.3 i + 0.1), v (phase 1.7), a/tau (2.9).
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

static Eigen::VectorXd state(int n, double phase) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = 0.7 * std::sin(1.3 * i + phase);
  return x;
}

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s <urdf> <rnea|aba|crba> <calls> [local|world]\n", argv[0]);
    return 2;
  }
  // The parser lives in PyPI's prebuilt libpinocchio_parsers, compiled without -march=native:
  // the Model it fills is never destroyed here (its destructor across that boundary crashes),
  // the process ends with _Exit after printing.
  pinocchio::Model& model = *new pinocchio::Model;
  pinocchio::urdf::buildModel(argv[1], model);
  pinocchio::Data data(model);
  const std::string alg = argv[2];
  const long calls = std::atol(argv[3]);
  const bool world = argc > 4 && std::string(argv[4]) == "world";
  const auto conv = world ? pinocchio::Convention::WORLD : pinocchio::Convention::LOCAL;
  const Eigen::VectorXd q = state(model.nq, 0.1), v = state(model.nv, 1.7),
                        a = state(model.nv, 2.9);
  double acc = 0.0;
  auto run = [&](long n) {
    for (long k = 0; k < n; ++k) {
      if (alg == "rnea") {
        acc += pinocchio::rnea(model, data, q, v, a)[0];
      } else if (alg == "aba") {
        acc += pinocchio::aba(model, data, q, v, a, conv)[0];
      } else {
        acc += pinocchio::crba(model, data, q, conv)(0, 0);
      }
      // Keep the compiler from hoisting the loop-invariant call.
      asm volatile("" : : "g"(&data) : "memory");
    }
  };
  run(calls / 10);
  const auto t0 = std::chrono::steady_clock::now();
  run(calls);
  const auto t1 = std::chrono::steady_clock::now();
  const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / double(calls);
  // The result's norm (independent of the joint order) for a check against gait_dyn's.
  double norm = 0.0;
  if (alg == "rnea") norm = pinocchio::rnea(model, data, q, v, a).norm();
  std::printf("%.1f\n", ns);
  std::fprintf(stderr, "norm %.12g\n", norm);
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(std::isfinite(acc) ? 0 : 1);
}
