// SPDX-License-Identifier: BSD-3-Clause
// Soak (issue 15, item 4): a looping scenario tracked for many frames. The first second of
// `dress` (pants, hand rendered and masked) is rendered once and played forwards and
// backwards in a loop; the tracker must allocate nothing after the first frame, keep every
// model point finite and the constraint violation bounded, not drift from loop to loop, and
// give bit-identical results in a second run and with 2 edge threads instead of 1.
// 2,000 frames by default; ABCM_SOAK_FRAMES=100000 runs the length (the repeated
// runs stay at 2,000 frames), and prints time and memory.
#include <abcm/perception.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "../../examples/cli/track_session.hpp"
#include "allocation_counter.hpp"

namespace ap = abcm::perception;
namespace cli = abcm::cli;

namespace {

// The loop: frames 1..n-1 of the scenario, then back down to 2 (no jump at either end).
struct Loop {
  std::vector<abcm::sim::Frame<double>> frames;
  std::vector<std::vector<std::uint8_t>> masks;
  abcm::sim::Camera<double> camera;
  std::vector<int> order;
};

const Loop& dress_loop() {
  static const Loop loop = [] {
    cli::TrackOptions opt;
    opt.scenario = "dress";
    opt.seed = 2;
    opt.show_hand = true;
    abcm::sim::Scenario<double> s(opt.category, opt.scenario, opt.seed, cli::scenario_options(opt));
    Loop l;
    l.camera = s.camera();
    const int n = 31;
    for (int f = 0; f < n; ++f) {
      if (f > 0) s.advance();
      l.frames.push_back(s.render());
      l.masks.emplace_back();
      cli::hand_mask(l.frames.back(), l.masks.back());
    }
    for (int f = 1; f < n; ++f)
      l.order.push_back(f);
    for (int f = n - 2; f >= 2; --f)
      l.order.push_back(f);
    return l;
  }();
  return loop;
}

// Resident memory of this process (kB), 0 when /proc is not there.
long rss_kb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * 4;
}

struct Soak {
  std::vector<std::uint64_t> hash;  // FNV-1a of the model after each frame, chained
  long allocations_after_first = 0;
  bool finite = true;
  double max_violation = 0;
  std::uint32_t faults = 0;            // every TrackerFault bit seen
  std::vector<double> loop_error;      // mean boundary error (mm) at the end of each loop
  std::vector<double> loop_violation;  // largest constraint violation in each loop
  long rss_first = 0, rss_last = 0;
  double seconds = 0;
};

std::uint64_t fnv(std::uint64_t h, const abcm::Points3<double>& x) {
  const auto* p = reinterpret_cast<const unsigned char*>(x.data());
  for (std::size_t i = 0, n = std::size_t(x.size()) * sizeof(double); i < n; ++i)
    h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

Soak soak(int frames, int threads) {
  const Loop& loop = dress_loop();
  auto settings = cli::tracker_settings(loop.camera);
  settings.edges.threads = threads;
  auto garment =
      cli::garment_from_truth(loop.frames[0].truth, cli::garment_parameters("constrained"), 32);
  ap::Tracker<double> tracker(settings);
  using Cloud = ap::OrganizedCloud<double>;
  std::vector<Cloud> clouds;
  for (const auto& f : loop.frames)
    clouds.push_back(Cloud::from_packed(f.cloud.xyz, f.cloud.width, f.cloud.height));
  Soak s;
  s.hash.assign(std::size_t(frames), 0);  // written now: its pages count before frame 1
  s.loop_error.reserve(std::size_t(frames) / loop.order.size() + 1);
  s.loop_violation.reserve(s.loop_error.capacity());
  double violation = 0;  // this loop's largest
  std::uint64_t h = 1469598103934665603ULL;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t period = loop.order.size();
  for (int i = 0; i < frames; ++i) {
    const int f = loop.order[std::size_t(i) % period];
    const long before = abcm_test::allocation_count();
    const auto& d =
        tracker.track(garment, clouds[std::size_t(f)], loop.masks[std::size_t(f)].data(),
                      int(loop.frames[0].cloud.width), int(loop.frames[0].cloud.height));
    const auto& x = garment.store().positions();
    s.finite = s.finite && x.allFinite() && std::isfinite(d.constraint_violation);
    s.max_violation = std::max(s.max_violation, double(d.constraint_violation));
    violation = std::max(violation, double(d.constraint_violation));
    s.faults |= d.faults;
    h = fnv(h, x);
    s.hash[std::size_t(i)] = h;
    if (i > 0) s.allocations_after_first += abcm_test::allocation_count() - before;
    if (i == 0) s.rss_first = rss_kb();
    if ((std::size_t(i) + 1) % period == 0) {  // the end of a loop: frame 2, garment down
      const auto& t = loop.frames[std::size_t(f)].truth;
      double e = 0;
      for (std::size_t k = 0; k < t.openings.size(); ++k)
        e += 1000 *
             ap::boundary_error(garment.opening_points(abcm::Index(k)), t.openings[k].loop_table);
      s.loop_error.push_back(e / double(t.openings.size()));
      s.loop_violation.push_back(violation);
      violation = 0;
    }
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.rss_last = rss_kb();
  return s;
}

int soak_frames() {
  if (const char* env = std::getenv("ABCM_SOAK_FRAMES")) {
    const int n = std::atoi(env);
    if (n >= 100) return n;
  }
  return 2000;
}

}  // namespace

TEST_CASE("tracker soak: a looping scene, constant memory, finite, bit-identical",
          "[perception][soak]") {
  const int frames = soak_frames();
  const int repeat = std::min(frames, 2000);
  const Soak a = soak(frames, 1);
  const Soak b = soak(repeat, 2);  // two edge threads
  const Soak c = soak(repeat, 1);  // a second run
  const double first = a.loop_error.front(), last = a.loop_error.back();
  double worst = 0;
  for (double e : a.loop_error)
    worst = std::max(worst, e);
  char line[512];
  std::snprintf(line, sizeof(line),
                "soak: %d frames (%zu loops) in %.1f s (%.2f ms/frame); allocations after frame "
                "1: %ld; RSS %ld kB after frame 1, %ld kB at the end; max constraint violation "
                "%.3g; boundary error at the end of a loop: first %.2f mm, last %.2f mm, worst "
                "%.2f mm; faults seen %#x",
                frames, a.loop_error.size(), a.seconds, 1000 * a.seconds / frames,
                a.allocations_after_first, a.rss_first, a.rss_last, a.max_violation, first, last,
                worst, unsigned(a.faults));
  INFO(line);
  if (frames > 2000) {
    std::printf("%s\n", line);
    for (std::size_t l = 0; l < a.loop_error.size();
         l += std::max<std::size_t>(1, a.loop_error.size() / 20))
      std::printf("  loop %zu: error %.2f mm, max violation %.4f\n", l, a.loop_error[l],
                  a.loop_violation[l]);
  }
  CHECK(a.allocations_after_first == 0);
  CHECK(a.rss_last <= a.rss_first + 1024);  // no growth beyond 1 MB of noise
  CHECK(a.finite);
  // good data: no fault but (perhaps) frames without edges
  CHECK((a.faults & ~std::uint32_t(ap::kNoEdges)) == 0);
  // bounded: the normal `dress` run's largest is 0.049 (`abcm track --scenario dress --seed
  // 11`), and the last loop's is no larger than the first's by more than 0.01
  CHECK(a.max_violation < 0.1);
  CHECK(a.loop_violation.back() <= a.loop_violation.front() + 0.01);
  CHECK(last < first + 3.0);  // no drift from loop to loop
  CHECK(worst < 20.0);
  // bit-identical: the chained hash of every frame's model
  CHECK(b.finite);
  CHECK(c.finite);
  REQUIRE(b.hash.size() == std::size_t(repeat));
  CHECK(std::memcmp(a.hash.data(), b.hash.data(), sizeof(std::uint64_t) * std::size_t(repeat)) ==
        0);
  CHECK(std::memcmp(a.hash.data(), c.hash.data(), sizeof(std::uint64_t) * std::size_t(repeat)) ==
        0);
}
