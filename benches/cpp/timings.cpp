// Pinocchio's side of the Rust-vs-C++ comparison (benches/cpp/compare.py, `make bench-cpp`).
//
//   timings URDF TIP_FRAME [BASE] [--states N] [--check K] [--serve]
//
// Loads URDF with pinocchio::urdf::buildModel and reduces it to the chain BASE → TIP the way
// limbkin builds its model: every joint that does not support TIP is locked at neutral with
// buildReducedModel (its subtree's inertia merges into the chain link carrying it). The
// protocol is the one of benches/timings.rs: N (default 100,000) states q, v, a with every
// entry in [-1, 1] are generated ahead from SplitMix64(seed 42), drawn state by state in the
// order q, v, a (so both programs time the very same states); then each algorithm runs once
// over all states and one line `NAME MICROSECONDS` (mean per call) is printed.
//
// --check K prints, instead of the timings, every algorithm's output on the first K states
// at full precision (`check K NAME x0 x1 ...`, matrices column-major) for the comparison
// with limbkin.
//
// --serve reads commands `NAME K0 COUNT` from stdin, one per line, and answers each with one
// line: the mean microseconds per call of NAME over the states K0, K0 + 1, ... (COUNT of them,
// modulo N), after 16 untimed calls. benches/cpp/compare.py drives this program and the Rust
// one in alternating bursts of a thousand states, so both sides see the same machine (a
// shared VM's speed drifts by 2x over tenths of a second).
//
// Build (generic x86-64; -march=native crashes through an Eigen alignment mismatch with the
// prebuilt libraries): see benches/cpp/compare.py.

#include <pinocchio/parsers/urdf.hpp>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace pin = pinocchio;
using Clock = std::chrono::steady_clock;

// Keeps `value` (and everything it points to) alive: the compiler must assume the asm
// reads and writes all memory, so no call whose result reaches here can be elided.
template<typename T>
static inline void do_not_optimize(T const & value)
{
  asm volatile("" : : "r"(&value) : "memory");
}
static volatile double sink;

// SplitMix64 → uniform in [-1, 1): bit-identical to benches/timings.rs.
struct SplitMix64
{
  std::uint64_t s;
  double next()
  {
    s += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return double(z >> 11) / double(std::uint64_t(1) << 53) * 2.0 - 1.0;
  }
};

[[noreturn]] static void die(const std::string & msg)
{
  std::fprintf(stderr, "timings: %s\n", msg.c_str());
  std::exit(2);
}

template<typename Derived>
static void print_check(std::size_t k, const char * name, const Eigen::MatrixBase<Derived> & m)
{
  std::printf("check %zu %s", k, name);
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      std::printf(" %.17g", double(m(r, c)));
  std::printf("\n");
}

// Pinocchio's crba and computeMinverse fill only the upper triangle; limbkin returns the
// full symmetric matrix, so the lower triangle is copied in (counted in the timing).
template<typename Derived>
static inline void symmetrize(const Eigen::MatrixBase<Derived> & m_)
{
  Derived & m = const_cast<Derived &>(m_.derived());
  m.template triangularView<Eigen::StrictlyLower>() =
    m.transpose().template triangularView<Eigen::StrictlyLower>();
}

static int run(int argc, char ** argv)
{
  std::vector<std::string> pos;
  std::size_t n_states = 100000, n_check = 0;
  bool serve = false;
  for (int i = 1; i < argc; ++i)
  {
    std::string a = argv[i];
    if (a == "--serve")
      serve = true;
    else if ((a == "--states" || a == "--check") && i + 1 < argc)
      (a == "--states" ? n_states : n_check) = std::strtoul(argv[++i], nullptr, 10);
    else if (a.rfind("--", 0) == 0)
      die("unknown option " + a);
    else
      pos.push_back(a);
  }
  if (pos.size() < 2 || pos.size() > 3)
  {
    std::fprintf(
      stderr, "usage: timings URDF TIP_FRAME [BASE] [--states N] [--check K] [--serve]\n");
    return 2;
  }
  if (n_states == 0)
    die("--states must be positive");

  pin::Model full;
  pin::urdf::buildModel(pos[0], full);
  if (!full.existFrame(pos[1]))
    die("no frame " + pos[1] + " in " + pos[0]);
  const pin::JointIndex tip_joint = full.frames[full.getFrameId(pos[1])].parentJoint;
  // the moving joints: those supporting TIP, below BASE's joint when BASE is given
  std::vector<pin::JointIndex> chain = full.supports[tip_joint]; // universe, ..., tip_joint
  if (pos.size() == 3)
  {
    if (!full.existFrame(pos[2]))
      die("no frame " + pos[2] + " in " + pos[0]);
    const pin::JointIndex base_joint = full.frames[full.getFrameId(pos[2])].parentJoint;
    const auto at = std::find(chain.begin(), chain.end(), base_joint);
    if (at == chain.end())
      die(pos[2] + " is not above " + pos[1]);
    chain.erase(chain.begin(), at + 1);
    if (base_joint != 0)
      // limbkin expresses everything in BASE; Pinocchio here in the URDF root (with the
      // joints above BASE locked at neutral)
      std::fprintf(
        stderr, "timings: note: %s is not the root link; poses are in the root frame\n",
        pos[2].c_str());
  }
  std::vector<pin::JointIndex> locked;
  for (pin::JointIndex j = 1; j < pin::JointIndex(full.njoints); ++j)
    if (std::find(chain.begin(), chain.end(), j) == chain.end())
      locked.push_back(j);
  const pin::Model model =
    locked.empty() ? full : pin::buildReducedModel(full, locked, pin::neutral(full));
  pin::Data data(model);
  if (model.nq != model.nv)
    die("joints with nq != nv (continuous, free flyer, ...) are not supported");
  const pin::FrameIndex tip = model.getFrameId(pos[1]);
  const int n = model.nv;

  // the states, generated ahead
  SplitMix64 rng{42};
  std::vector<Eigen::VectorXd> qs(n_states), vs(n_states), as(n_states);
  for (std::size_t k = 0; k < n_states; ++k)
  {
    for (auto * x : {&qs[k], &vs[k], &as[k]})
    {
      x->resize(n);
      for (int i = 0; i < n; ++i)
        (*x)[i] = rng.next();
    }
  }

  pin::Data::Matrix6x J = pin::Data::Matrix6x::Zero(6, n), dJ = pin::Data::Matrix6x::Zero(6, n);
  const auto LWA = pin::LOCAL_WORLD_ALIGNED;

  // The algorithms, on state k; each leaves its output in data / J / dJ. `time_burst` runs one
  // over a range of states (the loop is instantiated per algorithm: no indirect call).
  auto fk = [&](std::size_t k) {
    pin::forwardKinematics(model, data, qs[k]);
    do_not_optimize(pin::updateFramePlacement(model, data, tip));
  };
  auto jacobian = [&](std::size_t k) {
    pin::computeFrameJacobian(model, data, qs[k], tip, LWA, J);
    do_not_optimize(J);
  };
  auto jacobian_dot = [&](std::size_t k) {
    pin::computeJointJacobiansTimeVariation(model, data, qs[k], vs[k]);
    pin::getFrameJacobianTimeVariation(model, data, tip, LWA, dJ);
    do_not_optimize(dJ);
  };
  auto rnea = [&](std::size_t k) { do_not_optimize(pin::rnea(model, data, qs[k], vs[k], as[k])); };
  auto gravity = [&](std::size_t k) {
    do_not_optimize(pin::computeGeneralizedGravity(model, data, qs[k]));
  };
  // crba fills only the upper triangle (pinocchio/algorithm/crba.hpp); limbkin fills both,
  // so the strictly lower triangle is copied in here (and counted in the time)
  auto crba = [&](std::size_t k) {
    pin::crba(model, data, qs[k], pin::Convention::LOCAL);
    symmetrize(data.M);
    do_not_optimize(data.M);
  };
  // the same with Pinocchio 3's WORLD convention (an extra row of the table)
  auto crba_world = [&](std::size_t k) {
    pin::crba(model, data, qs[k], pin::Convention::WORLD);
    symmetrize(data.M);
    do_not_optimize(data.M);
  };
  // the third random vector serves as tau
  auto aba = [&](std::size_t k) {
    do_not_optimize(pin::aba(model, data, qs[k], vs[k], as[k], pin::Convention::LOCAL));
  };
  auto aba_world = [&](std::size_t k) {
    do_not_optimize(pin::aba(model, data, qs[k], vs[k], as[k], pin::Convention::WORLD));
  };
  // computeMinverse fills only the upper triangle too (pinocchio/algorithm/aba.hpp): the
  // lower one is copied in, as for crba
  auto minv = [&](std::size_t k) {
    pin::computeMinverse(model, data, qs[k]);
    symmetrize(data.Minv);
    do_not_optimize(data.Minv);
  };
  auto coriolis = [&](std::size_t k) {
    do_not_optimize(pin::computeCoriolisMatrix(model, data, qs[k], vs[k]));
  };

  if (n_check > 0)
  {
    for (std::size_t k = 0; k < std::min(n_check, n_states); ++k)
    {
      fk(k);
      const pin::SE3 & M = data.oMf[tip];
      Eigen::Matrix<double, 3, 4> Rp;
      Rp << M.rotation(), M.translation();
      print_check(k, "fk", Rp);
      jacobian(k);
      print_check(k, "jacobian", J);
      jacobian_dot(k);
      print_check(k, "jacobian_dot", dJ);
      rnea(k);
      print_check(k, "rnea", data.tau);
      gravity(k);
      print_check(k, "gravity", data.g);
      crba(k);
      print_check(k, "crba", data.M);
      crba_world(k);
      print_check(k, "crba_world", data.M);
      aba(k);
      print_check(k, "aba", data.ddq);
      aba_world(k);
      print_check(k, "aba_world", data.ddq);
      minv(k);
      print_check(k, "minv", data.Minv);
      coriolis(k);
      print_check(k, "coriolis", data.C);
    }
    return 0;
  }

  // the mean time per call of `run` over COUNT states from K0 (modulo N), after 16 untimed
  auto time_burst = [&](auto && run, std::size_t k0, std::size_t count) {
    for (std::size_t k = 0; k < 16; ++k)
      run((k0 + k) % n_states);
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < count; ++k)
      run((k0 + k) % n_states);
    const auto t1 = Clock::now();
    sink = data.tau[0] + data.M(0, 0) + J(0, 0) + dJ(0, 0);
    return std::chrono::duration<double, std::micro>(t1 - t0).count() / double(count);
  };
  // every algorithm by name; false for an unknown one
  auto dispatch = [&](const std::string & name, std::size_t k0, std::size_t count, double & us) {
    if (name == "fk") us = time_burst(fk, k0, count);
    else if (name == "jacobian") us = time_burst(jacobian, k0, count);
    else if (name == "jacobian_dot") us = time_burst(jacobian_dot, k0, count);
    else if (name == "rnea") us = time_burst(rnea, k0, count);
    else if (name == "gravity") us = time_burst(gravity, k0, count);
    else if (name == "crba") us = time_burst(crba, k0, count);
    else if (name == "crba_world") us = time_burst(crba_world, k0, count);
    else if (name == "aba") us = time_burst(aba, k0, count);
    else if (name == "aba_world") us = time_burst(aba_world, k0, count);
    else if (name == "minv") us = time_burst(minv, k0, count);
    else if (name == "coriolis") us = time_burst(coriolis, k0, count);
    else return false;
    return true;
  };
  static const char * const names[] = {"fk",       "jacobian",   "jacobian_dot", "rnea",
                                       "gravity",  "crba",       "crba_world",   "aba",
                                       "aba_world", "minv",      "coriolis"};

  if (serve)
  {
    char name[64];
    unsigned long long k0, count;
    char line[256];
    while (std::fgets(line, sizeof line, stdin))
    {
      double us = 0.0;
      if (std::sscanf(line, "%63s %llu %llu", name, &k0, &count) != 3 || count == 0
          || !dispatch(name, std::size_t(k0), std::size_t(count), us))
      {
        std::printf("error %s", line);
        std::fflush(stdout);
        continue;
      }
      std::printf("%.6f\n", us);
      std::fflush(stdout);
    }
    return 0;
  }

  // each algorithm once over all states, after a warm-up of 1,000
  for (const char * name : names)
  {
    double us = 0.0;
    dispatch(name, 0, std::min<std::size_t>(n_states, 1000), us);
    dispatch(name, 0, n_states, us);
    std::printf("%s %.4f\n", name, us);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char ** argv)
{
  try
  {
    return run(argc, argv);
  }
  catch (const std::exception & e)
  {
    die(e.what());
  }
}
