// Pinocchio's own C++ algorithms in a C++ loop over the samples fruitarm is timed on: the honest
// peer of the batch kernels (benchmarks/kernels.py builds, runs and reads this program).
//
//   pin_loop MODEL SAMPLES RESULTS REPEATS
//
// MODEL (text, written by benchmarks/pin_cpp.py): "n", then one line per joint
//   "R|P  origin(12)  rest(12)  mass  com(3)  inertia(9)  armature"
// with a 3x4 pose as its rotation row by row then its translation, and a last line, gravity (3):
// the model of fruitarm.pinocchio.to_pinocchio built the same way (joint about z, placed at
// `origin`, link inertia and next joint carried by `rest`).
// SAMPLES (binary): int64 N, int64 n, then q, qd, qdd, tau, each N x n doubles, row-major.
// RESULTS (binary, written): rnea, computeGeneralizedGravity, crba with its lower triangle
// filled, aba of every sample (N x n, N x n, N x n x n, N x n doubles), for the check that comes
// before any timing. Standard output: one JSON line of per-sample times (ns), for 1 and 2 threads
// (OpenMP, one Data per thread), every repeat kept (the caller reports best and spread).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"

namespace pin = pinocchio;
using Vec = Eigen::VectorXd;

static pin::SE3 read_pose(std::istream& in) {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in >> R(r, c);
  for (int r = 0; r < 3; ++r) in >> p(r);
  return pin::SE3(R, p);
}

static pin::Model read_model(const char* path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot read ") + path);
  int n = 0;
  in >> n;
  pin::Model model;
  pin::JointIndex parent = 0;
  Vec armature(n);
  for (int j = 0; j < n; ++j) {
    std::string kind;
    in >> kind;
    pin::SE3 origin = read_pose(in), rest = read_pose(in);
    double m;
    Eigen::Vector3d com;
    Eigen::Matrix3d I;
    in >> m >> com(0) >> com(1) >> com(2);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) in >> I(r, c);
    in >> armature(j);
    const std::string name = "joint" + std::to_string(j + 1);
    pin::JointIndex jid =
        kind == "P" ? model.addJoint(parent, pin::JointModelPZ(), origin, name)
                    : model.addJoint(parent, pin::JointModelRZ(), origin, name);
    model.appendBodyToJoint(jid, rest.act(pin::Inertia(m, com, I)), pin::SE3::Identity());
    parent = jid;
  }
  Eigen::Vector3d g;
  in >> g(0) >> g(1) >> g(2);
  if (!in) throw std::runtime_error(std::string("malformed model file ") + path);
  model.gravity.linear(g);
  model.armature = armature;
  return model;
}

struct Samples {
  std::int64_t N = 0, n = 0;
  std::vector<double> q, qd, qdd, tau;
};

static Samples read_samples(const char* path) {
  std::ifstream in(path, std::ios::binary);
  Samples s;
  in.read(reinterpret_cast<char*>(&s.N), 8);
  in.read(reinterpret_cast<char*>(&s.n), 8);
  for (auto* v : {&s.q, &s.qd, &s.qdd, &s.tau}) {
    v->resize(s.N * s.n);
    in.read(reinterpret_cast<char*>(v->data()), v->size() * 8);
  }
  if (!in) throw std::runtime_error(std::string("malformed samples file ") + path);
  return s;
}

using Map = Eigen::Map<const Vec>;

// One pass of algorithm `which` over every sample, split over `threads` (one Data each); results
// into `out` (when not null). Returns the wall time in seconds.
static double pass(const pin::Model& model, std::vector<pin::Data>& datas, const Samples& s,
                   int which, int threads, double* out) {
  const std::int64_t N = s.N, n = s.n;
  auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads)
  {
    pin::Data& data = datas[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < N; ++i) {
      Map q(&s.q[i * n], n), qd(&s.qd[i * n], n), qdd(&s.qdd[i * n], n), tau(&s.tau[i * n], n);
      if (which == 0) {
        pin::rnea(model, data, q, qd, qdd);
        if (out) Eigen::Map<Vec>(out + i * n, n) = data.tau;
      } else if (which == 1) {
        pin::computeGeneralizedGravity(model, data, q);
        if (out) Eigen::Map<Vec>(out + i * n, n) = data.g;
      } else if (which == 2) {
        pin::crba(model, data, q, pin::Convention::WORLD);
        data.M.triangularView<Eigen::StrictlyLower>() =
            data.M.transpose().triangularView<Eigen::StrictlyLower>();
        if (out) Eigen::Map<Eigen::MatrixXd>(out + i * n * n, n, n) = data.M;
      } else {
        pin::aba(model, data, q, qd, tau, pin::Convention::WORLD);
        if (out) Eigen::Map<Vec>(out + i * n, n) = data.ddq;
      }
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: pin_loop MODEL SAMPLES RESULTS REPEATS\n";
    return 2;
  }
  try {
    const pin::Model model = read_model(argv[1]);
    const Samples s = read_samples(argv[2]);
    const int repeats = std::stoi(argv[4]);
    if (s.n != model.nv) throw std::runtime_error("samples do not match the model");
    std::vector<pin::Data> datas(2, pin::Data(model));
    const std::int64_t N = s.N, n = s.n;
    std::vector<double> res(N * n * 3 + N * n * n);
    pass(model, datas, s, 0, 1, res.data());
    pass(model, datas, s, 1, 1, res.data() + N * n);
    pass(model, datas, s, 2, 1, res.data() + 2 * N * n);
    pass(model, datas, s, 3, 1, res.data() + 2 * N * n + N * n * n);
    std::ofstream(argv[3], std::ios::binary)
        .write(reinterpret_cast<const char*>(res.data()), res.size() * 8);
    const char* names[] = {"rne", "gravload", "inertia", "accel"};
    std::ostringstream js;
    js << "{";
    for (int threads = 1; threads <= 2; ++threads) {
      for (int a = 0; a < 4; ++a) {
        js << (threads == 1 && a == 0 ? "" : ", ") << '"' << names[a] << ' ' << threads
           << "\": [";
        for (int r = 0; r < repeats; ++r) {  // algorithms interleaved by the caller's repeats
          double t = pass(model, datas, s, a, threads, nullptr);
          js << (r ? ", " : "") << t / N * 1e9;
        }
        js << "]";
      }
    }
    js << ", \"eigen\": \"" << EIGEN_WORLD_VERSION << '.' << EIGEN_MAJOR_VERSION << '.'
       << EIGEN_MINOR_VERSION << "\", \"pinocchio\": \"" << PINOCCHIO_VERSION << "\"}";
    std::cout << js.str() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "pin_loop: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
