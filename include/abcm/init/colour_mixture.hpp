// SPDX-License-Identifier: BSD-3-Clause
/// @file colour_mixture.hpp
/// @brief A Gaussian mixture with diagonal covariances over small fixed-size feature vectors
/// (colour plus texture), fitted by k-means++ seeding and expectation-maximisation: the
/// colour models of the colour-only segmentation (colour_segmentation.hpp), which must
/// describe a background of several tones (floor boards, a patterned cloth) that one
/// Gaussian cannot.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace abcm::init {

/// @brief A mixture of Gaussians with diagonal covariances over D-dimensional features.
template <int D>
class DiagonalMixture {
 public:
  /// One feature vector.
  using Feature = std::array<float, std::size_t(D)>;
  /// The most components a mixture has.
  static constexpr std::size_t kMaxComponents = 64;

  /// @brief Fits up to `components` (at most kMaxComponents) Gaussians to `samples` (at most
  /// `max_samples` of them, taken at a regular stride): k-means++ seeding (fixed seed, so the fit
  /// is deterministic), then `iterations` EM steps; variances are floored at `variance_floor`;
  /// components whose weight ends below `min_weight` are dropped (unless that would drop all).
  /// Fewer samples than components give fewer components; no samples leave the mixture empty().
  void fit(const std::vector<Feature>& samples, int components, int iterations = 8,
           float variance_floor = 4.0f, std::size_t max_samples = 20000, double min_weight = 0.0) {
    weight_.clear();
    mean_.clear();
    var_.clear();
    log_norm_.clear();
    if (samples.empty() || components < 1) return;
    const std::size_t stride =
        std::max<std::size_t>(1, samples.size() / std::max<std::size_t>(1, max_samples));
    std::vector<Feature> x;
    x.reserve(samples.size() / stride + 1);
    for (std::size_t i = 0; i < samples.size(); i += stride)
      x.push_back(samples[i]);
    const std::size_t n = x.size();
    const std::size_t K = std::min<std::size_t>({std::size_t(components), n, kMaxComponents});
    // k-means++ seeding
    std::mt19937 rng(12345u);
    std::vector<Feature> centre{x[n / 2]};
    std::vector<double> d2(n, std::numeric_limits<double>::max());
    while (centre.size() < K) {
      double total = 0;
      for (std::size_t i = 0; i < n; ++i) {
        d2[i] = std::min(d2[i], squared_distance(x[i], centre.back()));
        total += d2[i];
      }
      if (!(total > 0)) break;  // all samples coincide with a centre
      double r = std::uniform_real_distribution<double>(0.0, total)(rng);
      std::size_t pick = n - 1;
      for (std::size_t i = 0; i < n; ++i) {
        r -= d2[i];
        if (r <= 0) {
          pick = i;
          break;
        }
      }
      centre.push_back(x[pick]);
    }
    const std::size_t k = centre.size();
    mean_ = centre;
    var_.assign(k, Feature{});
    weight_.assign(k, 1.0 / double(k));
    // initial variances: the samples' overall variance
    Feature mu{}, var{};
    for (const auto& s : x)
      for (int j = 0; j < D; ++j)
        mu[std::size_t(j)] += s[std::size_t(j)] / float(n);
    for (const auto& s : x)
      for (int j = 0; j < D; ++j) {
        const float e = s[std::size_t(j)] - mu[std::size_t(j)];
        var[std::size_t(j)] += e * e / float(n);
      }
    for (auto& v : var_)
      for (int j = 0; j < D; ++j)
        v[std::size_t(j)] = std::max(var[std::size_t(j)], variance_floor);
    update_norms();
    // EM
    std::vector<double> resp(n * k);
    for (int it = 0; it < iterations; ++it) {
      for (std::size_t i = 0; i < n; ++i) {
        double best = -std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < k; ++c) {
          resp[i * k + c] = component_log_density(c, x[i]);
          best = std::max(best, resp[i * k + c]);
        }
        double sum = 0;
        for (std::size_t c = 0; c < k; ++c)
          sum += (resp[i * k + c] = std::exp(resp[i * k + c] - best));
        for (std::size_t c = 0; c < k; ++c)
          resp[i * k + c] /= sum;
      }
      for (std::size_t c = 0; c < k; ++c) {
        double w = 0;
        std::array<double, std::size_t(D)> m{}, q{};
        for (std::size_t i = 0; i < n; ++i) {
          const double r = resp[i * k + c];
          w += r;
          for (int j = 0; j < D; ++j) {
            m[std::size_t(j)] += r * x[i][std::size_t(j)];
            q[std::size_t(j)] += r * double(x[i][std::size_t(j)]) * x[i][std::size_t(j)];
          }
        }
        if (!(w > 1e-9)) {  // an empty component keeps its place with a tiny weight
          weight_[c] = 1e-12;
          continue;
        }
        weight_[c] = w / double(n);
        for (int j = 0; j < D; ++j) {
          const double mj = m[std::size_t(j)] / w;
          mean_[c][std::size_t(j)] = float(mj);
          var_[c][std::size_t(j)] =
              std::max(float(q[std::size_t(j)] / w - mj * mj), variance_floor);
        }
      }
      update_norms();
    }
    // components that explain too few samples (a small label on a garment) are dropped
    drop_if([&](std::size_t c) { return weight_[c] < min_weight; });
  }

  /// @brief Drops the components c with drop(c) true and renormalises the weights of the
  /// others; does nothing if that would drop them all.
  template <class Drop>
  void drop_if(Drop drop) {
    double total = 0;
    for (std::size_t c = 0; c < mean_.size(); ++c)
      if (!drop(c)) total += weight_[c];
    if (!(total > 0)) return;
    std::vector<char> gone(mean_.size());
    for (std::size_t c = 0; c < mean_.size(); ++c)
      gone[c] = drop(c) ? 1 : 0;
    std::size_t kept = 0;
    for (std::size_t c = 0; c < mean_.size(); ++c)
      if (!gone[c]) {
        weight_[kept] = weight_[c] / total;
        mean_[kept] = mean_[c];
        var_[kept] = var_[c];
        ++kept;
      }
    weight_.resize(kept);
    mean_.resize(kept);
    var_.resize(kept);
    update_norms();
  }

  /// True before a successful fit().
  bool empty() const { return mean_.empty(); }
  /// The number of components.
  std::size_t components() const { return mean_.size(); }
  /// The mean of component `c` (c < components()).
  const Feature& mean(std::size_t c) const { return mean_[c]; }
  /// The weight of component `c` (c < components()); the weights sum to 1.
  double weight(std::size_t c) const { return weight_[c]; }

  /// Log-density of `f` up to the constant -D/2 log(2 pi) shared by all mixtures;
  /// -infinity when empty().
  double log_density(const Feature& f) const {
    double best = -std::numeric_limits<double>::infinity();
    double l[kMaxComponents];
    const std::size_t k = mean_.size();
    std::size_t arg = 0;
    for (std::size_t c = 0; c < k; ++c)
      if ((l[c] = component_log_density(c, f)) > best) {
        best = l[c];
        arg = c;
      }
    if (!(best > -std::numeric_limits<double>::infinity())) return best;
    // log-sum-exp; components more than 30 below the best add less than 1e-13
    double sum = 1;
    for (std::size_t c = 0; c < k; ++c)
      if (c != arg && l[c] > best - 30) sum += std::exp(l[c] - best);
    return sum > 1 ? best + std::log(sum) : best;
  }

 private:
  static double squared_distance(const Feature& a, const Feature& b) {
    double s = 0;
    for (int j = 0; j < D; ++j) {
      const double e = double(a[std::size_t(j)]) - b[std::size_t(j)];
      s += e * e;
    }
    return s;
  }
  double component_log_density(std::size_t c, const Feature& f) const {
    double l = log_norm_[c];
    for (int j = 0; j < D; ++j) {
      const double e = double(f[std::size_t(j)]) - mean_[c][std::size_t(j)];
      l -= e * e * half_inverse_var_[c][std::size_t(j)];
    }
    return l;
  }
  void update_norms() {
    log_norm_.resize(mean_.size());
    half_inverse_var_.resize(mean_.size());
    for (std::size_t c = 0; c < mean_.size(); ++c) {
      for (int j = 0; j < D; ++j)
        half_inverse_var_[c][std::size_t(j)] = 0.5 / double(var_[c][std::size_t(j)]);
      double l = std::log(std::max(weight_[c], 1e-300));
      for (int j = 0; j < D; ++j)
        l -= 0.5 * std::log(double(var_[c][std::size_t(j)]));
      log_norm_[c] = l;
    }
  }

  std::vector<double> weight_;
  std::vector<Feature> mean_, var_;
  std::vector<double> log_norm_;
  std::vector<std::array<double, std::size_t(D)>> half_inverse_var_;  // 1 / (2 variance)
};

}  // namespace abcm::init
