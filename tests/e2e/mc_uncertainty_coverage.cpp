// Monte Carlo coverage of the reported uncertainties (ctest labels e2e and mc; ≈ 2–3 min).
// Two suites: the default screening at two bandwidths (below), and the cross-axis case at the end
// of the file (±2 % cross terms, Z + Y + X sweeps, nine-parameter fit).
//
// The default 8-DUT screening (4 MPU-9250, 4 LSM9DS1, 2 × 24 stops of 500 samples at 100 Hz) with
// the same parts every run and only the noise seed changed, 200 seeds, at two filter settings:
// 5 Hz (MPU-9250 lag-1 0.73: correlated noise) and 41 Hz (lag-1 0.08). The LSM9DS1 has no 5 Hz or
// 41 Hz setting: it runs at 119 Hz with its 50 Hz anti-aliasing filter in both (lag-1 0.07).
// For every reported u, the fraction of runs in which |value − truth| ≤ 2u must be 93–97 %
// (95.45 % for a Gaussian). The truths:
//   - fit bias and scale: the simulated part's configured bias and scale factor (the six-parameter
//     model is exact for the sim: misalignment is a rotation, invisible to |g|; the world's g is
//     the recipe's);
//   - offsets (eq. 2), pairs bias and scale, g_norm_std and g_norm_corrected_std: the mean of the
//     value over the 200 seeds (the noise-free value; a run with noise 0 is not it, since without
//     noise the LSB rounding is not averaged out and is a third of u). The mean over N seeds has
//     its own spread u/√N, which lowers the coverage of a correct u by a negligible 0.1 %;
//   - noise density: the configured 300 / 200 µg/√Hz.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "e2e_support.hpp"
#include "sim/sim_rig.hpp"

using namespace tr;

namespace {

struct Obs {
  double value, u;
};
// key: "<u name> <model>" -> truth key -> observations over seeds
using Table = std::map<std::string, std::map<std::string, std::vector<Obs>>>;

int seeds() {
  const char* s = std::getenv("TUMBLERIG_MC_SEEDS");
  return s ? std::atoi(s) : 200;
}

struct Coverage {
  int n = 0, in = 0;
  double rms_z = 0;  // rms of (value − truth)/u: 1 for a correct u
  double frac() const { return n ? double(in) / n : 0; }
};

Coverage coverage(const std::map<std::string, std::vector<Obs>>& by_truth, const std::map<std::string, double>* known) {
  Coverage c;
  double z2 = 0;
  for (const auto& [key, obs] : by_truth) {
    double truth = 0;
    if (known) truth = known->at(key);
    else {
      for (const auto& o : obs) truth += o.value;
      truth /= double(obs.size());
    }
    for (const auto& o : obs) {
      if (!(o.u > 0)) continue;
      const double z = (o.value - truth) / o.u;
      ++c.n;
      c.in += std::abs(z) <= 2;
      z2 += z * z;
    }
  }
  c.rms_z = c.n ? std::sqrt(z2 / c.n) : 0;
  return c;
}

}  // namespace

class UncertaintyCoverage : public ::testing::TestWithParam<double> {};

TEST_P(UncertaintyCoverage, TwoUCoversTheTruth95Percent) {
  const double bw = GetParam();
  auto recipe = config::load_recipe(e2e::fixture("recipes/eol_8dut.json"));
  recipe.capture.bandwidth_hz = bw;
  // The eq. 2 offsets from named stops (x: Z 0°, y: Z 90°, z: Y 90°). With the automatic choice,
  // x is the larger of two readings that tie but for noise (Z 0° and Y 0° both put x up): the max
  // of two is biased by +0.56u and spreads only 0.82u, so the offsets' and the corrected std's
  // coverage against the mean over seeds rises (measured: offsets 95.9–96.9 %, g_norm_corrected_std
  // 97.8–98.2 % at 5 Hz) for a reason that is the selection's, not the u's.
  recipe.offset_stops = {config::OffsetStop{config::SweepAxis::Z, 0}, config::OffsetStop{config::SweepAxis::Z, 90},
                         config::OffsetStop{config::SweepAxis::Y, 90}};
  config::RigConfig rig = config::default_sim_rig();
  rig.sim.devices_from_recipe = false;
  for (unsigned i = 0; i < recipe.devices.size(); ++i) rig.sim.devices.push_back(sim::typical_device(recipe.devices[i], 1, i));
  // The u are the measurement noise's. A warming die moves bias and scale by tempco·ΔT during the
  // run, which no noise u covers (temperature_drift bounds it): the dies stay at 25 °C here.
  rig.sim.die_warmup_c = 0;

  Table t;
  std::map<std::string, double> known;  // configured truths
  const int n_seeds = seeds();
  int marginal_checks = 0, checks = 0;  // typical parts, far from every limit: `marginal` must be rare
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < n_seeds; ++s) {
    rig.sim.seed = 1000 + uint64_t(s);
    const auto run = e2e::screen(recipe, rig, "mc");
    ASSERT_EQ(run.report.devices.size(), recipe.devices.size());
    for (size_t i = 0; i < run.report.devices.size(); ++i) {
      const auto& d = run.report.devices[i];
      ASSERT_TRUE(d.analysed) << d.error;
      const std::string model = d.spec.model == config::ChipModel::mpu9250 ? "mpu9250" : "lsm9ds1";
      const auto& cfg = rig.sim.devices[i];
      for (int k = 0; k < 3; ++k) {
        const std::string id = std::to_string(i) + "xyz"[k];
        t["offset " + model][id].push_back({d.analysis.offsets_mps2[k], d.analysis.offsets_u_mps2[k]});
        ASSERT_TRUE(d.calibration && d.calibration->fit.fitted) << d.calibration->fit.reason;
        const auto& fit = d.calibration->fit;
        t["fit_bias " + model][id].push_back({fit.bias_mps2[k], fit.bias_u_mps2[k]});
        t["fit_scale " + model][id].push_back({fit.scale_factor[k], fit.scale_u[k]});
        known["b" + id] = cfg.bias_mps2[k];
        known["s" + id] = cfg.scale_factor[k];
        const auto& p = d.calibration->pairs[k];
        if (p.determined) {
          t["pairs_bias " + model][id].push_back({p.bias_mps2, p.bias_u_mps2});
          t["pairs_scale " + model][id].push_back({p.scale_factor, p.scale_u});
        }
        const auto& nd = d.calibration->noise;
        if (nd.determined) {
          t["noise_density " + model][id].push_back({nd.density_ug_rthz[k], nd.density_u_ug_rthz[k]});
          known["n" + id] = model == "mpu9250" ? 300 : 200;
        }
      }
      for (const auto& c : d.checks) {
        ++checks;
        marginal_checks += c.marginal;
      }
      for (const auto& c : d.checks)
        if (c.name == "g_norm_std" || c.name == "g_norm_corrected_std")
          t[c.name + " " + model][std::to_string(i) + c.segment].push_back({c.value, c.u});
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Monte Carlo, %d seeds, recipe bandwidth %g Hz (%.1f s wall, %.3f s per 8-DUT run):\n", n_seeds, bw, wall,
              wall / n_seeds);
  std::printf("  marginal: %d of %d checks\n", marginal_checks, checks);
  EXPECT_LE(marginal_checks, checks / 1000);
  for (const auto& [name, by_truth] : t) {
    // Known truths: fit bias/scale (configured) and noise density; the rest: the mean over seeds.
    std::map<std::string, std::vector<Obs>> keyed;
    const std::map<std::string, double>* truth = nullptr;
    const char prefix = name.rfind("fit_bias", 0) == 0 ? 'b' : name.rfind("fit_scale", 0) == 0 ? 's'
                      : name.rfind("noise_density", 0) == 0 ? 'n' : 0;
    if (prefix) {
      for (const auto& [id, obs] : by_truth) keyed[std::string(1, prefix) + id] = obs;
      truth = &known;
    } else keyed = by_truth;
    const Coverage c = coverage(keyed, truth);
    double mean_u = 0;
    int nu = 0;
    for (const auto& [id, obs] : by_truth)
      for (const auto& o : obs) mean_u += o.u, ++nu;
    std::printf("  %-30s 2u coverage %5.1f %% of %5d   rms (x - truth)/u %.3f   mean u %.3g\n", name.c_str(),
                100 * c.frac(), c.n, c.rms_z, nu ? mean_u / nu : 0.0);
    ASSERT_GT(c.n, 0) << name;
    EXPECT_GE(c.frac(), 0.93) << name;
    EXPECT_LE(c.frac(), 0.97) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Bandwidths, UncertaintyCoverage, ::testing::Values(5.0, 41.0),
                         [](const auto& info) { return std::to_string(int(info.param)) + "Hz"; });

// Datasheet-size cross-axis terms (issue 9 item 4): the same 8 parts with all six C_ij at ±2 %
// (the MPU-9250's datasheet cross-axis sensitivity), swept about Z, Y and X and fitted with the
// nine-parameter model, the MPU-9250 behind its 5 Hz filter (correlated noise). The truths are
// exact, not first order: the sim reads m = diag(s)·(I + C)·M·f + b, whose Gram matrix has row
// lengths s_i·|row_i(I + C)| (the fitted scale) and cosines between the rows (the fitted
// cross_axis), whatever M. At 2 % the first-order C_ij + C_ji is off by up to C² ≈ 4e-4, tens of u.
TEST(UncertaintyCoverageCrossAxis, TwoUCoversTheTruthWithTwoPercentCrossTermsAndAnXSweep) {
  auto recipe = config::load_recipe(e2e::fixture("recipes/eol_xyz.json"));
  recipe.capture.bandwidth_hz = 5.0;
  recipe.calibration.model = config::CalibrationModel::bias_scale_cross_yz;
  config::RigConfig rig = config::default_sim_rig();
  rig.sim.devices_from_recipe = false;
  rig.sim.die_warmup_c = 0;  // as above: the u are the noise's
  std::vector<Eigen::Matrix3d> sensing;
  for (unsigned i = 0; i < recipe.devices.size(); ++i) {
    auto d = sim::typical_device(recipe.devices[i], 1, i);
    // ±2 % each, signs and sizes varied over the parts (|C_ij| from 1 to 2 %).
    for (unsigned c = 0; c < 6; ++c)
      d.cross_axis_pct[c] = ((c + i) % 2 ? 1.0 : -1.0) * (1.5 + 0.5 * std::sin(1.3 * double(c + 6 * i)));
    Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
    const auto& c = d.cross_axis_pct;
    a(0, 1) = c[0] / 100, a(0, 2) = c[1] / 100, a(1, 0) = c[2] / 100;
    a(1, 2) = c[3] / 100, a(2, 0) = c[4] / 100, a(2, 1) = c[5] / 100;
    sensing.push_back(Eigen::Vector3d(d.scale_factor[0], d.scale_factor[1], d.scale_factor[2]).asDiagonal() * a);
    rig.sim.devices.push_back(d);
  }
  Table t;
  std::map<std::string, double> known;
  const int n_seeds = seeds();
  const auto t0 = std::chrono::steady_clock::now();
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int s = 0; s < n_seeds; ++s) {
    rig.sim.seed = 5000 + uint64_t(s);
    const auto run = e2e::screen(recipe, rig, "mc-cross");
    ASSERT_EQ(run.report.devices.size(), recipe.devices.size());
    for (size_t i = 0; i < run.report.devices.size(); ++i) {
      const auto& d = run.report.devices[i];
      ASSERT_TRUE(d.analysed) << d.error;
      ASSERT_TRUE(d.calibration && d.calibration->fit.fitted) << d.calibration->fit.reason;
      const auto& fit = d.calibration->fit;
      const std::string model = d.spec.model == config::ChipModel::mpu9250 ? "mpu9250" : "lsm9ds1";
      const Eigen::Matrix3d& a = sensing[i];
      for (int k = 0; k < 3; ++k) {
        const std::string id = std::to_string(i) + "xyz"[k];
        t["fit_bias " + model][id].push_back({fit.bias_mps2[k], fit.bias_u_mps2[k]});
        t["fit_scale " + model][id].push_back({fit.scale_factor[k], fit.scale_u[k]});
        t["fit_cross_axis " + model][id].push_back({fit.cross_axis[k], fit.cross_axis_u[k]});
        known["b" + id] = rig.sim.devices[i].bias_mps2[k];
        known["s" + id] = a.row(k).norm();
        const auto ri = a.row(pairs[k][0]), rj = a.row(pairs[k][1]);
        known["c" + id] = ri.dot(rj) / (ri.norm() * rj.norm());
      }
    }
    std::filesystem::remove_all(run.dir);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Monte Carlo, %d seeds, ±2 %% cross terms, Z+Y+X sweeps, 9-parameter fit, 5 Hz (%.1f s wall, %.3f s per run):\n",
              n_seeds, wall, wall / n_seeds);
  for (const auto& [name, by_truth] : t) {
    const char prefix = name.rfind("fit_bias", 0) == 0 ? 'b' : name.rfind("fit_scale", 0) == 0 ? 's' : 'c';
    std::map<std::string, std::vector<Obs>> keyed;
    for (const auto& [id, obs] : by_truth) keyed[std::string(1, prefix) + id] = obs;
    const Coverage c = coverage(keyed, &known);
    double mean_u = 0;
    int nu = 0;
    for (const auto& [id, obs] : by_truth)
      for (const auto& o : obs) mean_u += o.u, ++nu;
    std::printf("  %-30s 2u coverage %5.1f %% of %5d   rms (x - truth)/u %.3f   mean u %.3g\n", name.c_str(),
                100 * c.frac(), c.n, c.rms_z, nu ? mean_u / nu : 0.0);
    ASSERT_GT(c.n, 0) << name;
    EXPECT_GE(c.frac(), 0.93) << name;
    EXPECT_LE(c.frac(), 0.97) << name;
  }
}
