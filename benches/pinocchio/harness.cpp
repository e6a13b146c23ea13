// Pinocchio's side of benches/pinocchio_compare.sh: times one algorithm on one model with the
// same plain loop as gait_dyn's `GAIT_DYN_TIME` mode (a tenth of the calls to warm up, then
// `calls` calls) and prints nanoseconds per call.
//
// Usage: harness <model.txt> <rnea|aba|crba> <calls> [local|world]
// <model.txt> is gait_dyn's `GAIT_DYN_DUMP=<urdf>` output: the URDF's joints in gait_dyn's order,
// uncollapsed, built here with Model::addJoint / appendBodyToJoint (RX/RY/RZ for coordinate
// axes, as Pinocchio's URDF parser does), so that everything is compiled from the headers with
// this file's flags and no prebuilt Pinocchio library is linked. The model is checked first:
// the norm of RNEA at the bench state must match gait_dyn's (printed in the dump).
// The state is gait_dyn's bench state: q_i = 0.7 sin(1.3 i + 0.1), v (phase 1.7), a/tau (2.9).
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

static Eigen::VectorXd state(int n, double phase) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = 0.7 * std::sin(1.3 * i + phase);
  return x;
}

static pinocchio::JointModel joint(const std::string& kind, const Eigen::Vector3d& a) {
  const bool x = a == Eigen::Vector3d::UnitX(), y = a == Eigen::Vector3d::UnitY(),
             z = a == Eigen::Vector3d::UnitZ();
  if (kind == "P") {
    if (x) return pinocchio::JointModelPX();
    if (y) return pinocchio::JointModelPY();
    if (z) return pinocchio::JointModelPZ();
    return pinocchio::JointModelPrismaticUnaligned(a);
  }
  if (x) return pinocchio::JointModelRX();
  if (y) return pinocchio::JointModelRY();
  if (z) return pinocchio::JointModelRZ();
  return pinocchio::JointModelRevoluteUnaligned(a);
}

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s <model.txt> <rnea|aba|crba> <calls> [local|world]\n", argv[0]);
    return 2;
  }
  pinocchio::Model model;
  std::ifstream in(argv[1]);
  std::string line;
  std::vector<pinocchio::JointIndex> ids;
  double expected_norm = NAN;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string head;
    s >> head;
    if (head == "gravity") {
      Eigen::Vector3d g;
      s >> g[0] >> g[1] >> g[2];
      model.gravity.linear(g);
      continue;
    }
    if (head == "norm") {
      s >> expected_norm;
      continue;
    }
    const int parent = std::stoi(head);
    std::string kind;
    Eigen::Vector3d axis, p, com;
    Eigen::Matrix3d r, ic;
    double mass;
    s >> kind >> axis[0] >> axis[1] >> axis[2];
    for (int k = 0; k < 9; ++k) s >> r(k / 3, k % 3);
    for (int k = 0; k < 3; ++k) s >> p[k];
    s >> mass >> com[0] >> com[1] >> com[2];
    for (int k = 0; k < 9; ++k) s >> ic(k / 3, k % 3);
    const pinocchio::JointIndex pid = parent < 0 ? 0 : ids[parent];
    const auto id = model.addJoint(pid, joint(kind, axis), pinocchio::SE3(r, p),
                                   "j" + std::to_string(ids.size()));
    model.appendBodyToJoint(id, pinocchio::Inertia(mass, com, ic), pinocchio::SE3::Identity());
    ids.push_back(id);
  }
  if (ids.empty()) {
    std::fprintf(stderr, "%s: no joints\n", argv[1]);
    return 2;
  }
  pinocchio::Data data(model);
  const std::string alg = argv[2];
  const long calls = std::atol(argv[3]);
  const bool world = argc > 4 && std::string(argv[4]) == "world";
  const auto conv = world ? pinocchio::Convention::WORLD : pinocchio::Convention::LOCAL;
  const Eigen::VectorXd q = state(model.nq, 0.1), v = state(model.nv, 1.7),
                        a = state(model.nv, 2.9);
  const double norm = pinocchio::rnea(model, data, q, v, a).norm();
  if (!(std::abs(norm - expected_norm) <= 1e-9 * std::abs(expected_norm))) {
    std::fprintf(stderr, "model check failed: |rnea| %.15e here, %.15e in gait_dyn\n", norm,
                 expected_norm);
    return 3;
  }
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
  std::printf("%.1f\n", std::chrono::duration<double, std::nano>(t1 - t0).count() / double(calls));
  return std::isfinite(acc) ? 0 : 1;
}
