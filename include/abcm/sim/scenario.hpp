// SPDX-License-Identifier: BSD-3-Clause
/// @file scenario.hpp
/// @brief Deterministic simulated scenes (flat, lift, cap, dress): a garment on a table, a
/// hand manipulating it, a simulated Kinect, and exact ground truth per frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/geometry/polygon.hpp"
#include "camera.hpp"
#include "cloth.hpp"
#include "garment_mesh.hpp"
#include "garment_template.hpp"
#include "hand.hpp"
#include "renderer.hpp"
#include "sensor.hpp"
#include "template_io.hpp"

namespace abcm::sim {

/// The scenario names: "flat", "lift", "cap", "dress", and "robot" (placed as "dress", no
/// scripted hand: a controller drives the cloth through mutable_cloth(), e.g. DressingWorld).
inline const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"flat", "lift", "cap", "dress", "robot"};
  return names;
}

/// @brief Options of a Scenario (every field has a working default).
template <class Scalar>
struct ScenarioOptions {
  std::string size = "child";                 ///< template size: "child" or "adult"
  std::string template_dir;                   ///< empty: template_directory()
  Background background = Background::Black;  ///< table top
  Scalar table_half_x = Scalar(0.8);          ///< half extent of the table top along x (m)
  Scalar table_half_y = Scalar(0.6);  ///< half extent along y (a floor: larger than the view)
  /// the garment's colour (RGB in [0, 1]); unset: one of six, drawn from the seed
  std::optional<Vec3<Scalar>> garment_color;
  Scalar frame_rate = Scalar(30);       ///< sensor frames per second
  int steps_per_frame = 4;              ///< cloth steps per frame (time step = 1 / (rate * steps))
  MeshOptions<Scalar> mesh;             ///< resolution and panel thickness
  bool vary = true;                     ///< random size / shape variation of the template
  TemplateVariation<Scalar> variation;  ///< its amounts
  ClothSettings<Scalar> cloth;          ///< cloth parameters (time_step is overwritten)
  KinectNoise<Scalar> noise;            ///< sensor noise (noise.enabled = false: exact images)
  bool show_hand = true;                ///< render the manipulating hand and arm
  bool crossing_arm = false;            ///< an extra arm sweeping across the view (occluder)
  bool make_cloud = true;               ///< fill Frame::cloud (the organized point cloud)
  bool slip = false;                    ///< dress: the grasp lets go at `slip_frame`
  int slip_frame = 75;                  ///< dress: frame of the slip
  Camera<Scalar> camera = Camera<Scalar>::kinect_above_table();  ///< the sensor (view 0)
  /// More sensors watching the same scene: views 1, 2, ... of Scenario::render(frame, view).
  std::vector<Camera<Scalar>> extra_cameras;
};

/// @brief Ground truth of one opening in one frame.
template <class Scalar>
struct OpeningTruth {
  std::string name;             ///< template name of the opening
  bool entry = false;           ///< true for b_0
  std::vector<Index> vertices;  ///< mesh vertex loop (Eq. 14 normal points into the garment)
  Points3<Scalar> loop_table;   ///< 3 x N loop in the table frame, metres
  Points3<Scalar> loop_camera;  ///< 3 x N loop in the camera frame, metres
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> loop_image;  ///< 2 x N pixel projections (u, v)
  std::vector<char> visible;  ///< per loop point: in the image and not occluded
  /// the segment a human would mark on a flat garment: pixels of t_a and t_b
  std::array<Eigen::Matrix<Scalar, 2, 1>, 2> image_segment;
  bool segment_valid = false;       ///< true when the garment lies flat (image_segment applies)
  Scalar opening_size = Scalar(0);  ///< S of Eq. (26) of loop_table
};

/// @brief Ground truth of the garment's skeleton in one frame (table frame): the central point
/// and, per branch (template order), the path points ending at the opening's centre.
template <class Scalar>
struct SkeletonTruth {
  Vec3<Scalar> center = Vec3<Scalar>::Zero();  ///< central point
  std::vector<std::string> openings;           ///< opening name of each branch
  std::vector<Points3<Scalar>> branches;       ///< 3 x K per branch, last = end point
};

/// @brief Ground truth of one frame.
template <class Scalar>
struct FrameTruth {
  int frame = 0;                             ///< frame index
  Scalar time = Scalar(0);                   ///< seconds since the start
  std::string category;                      ///< garment category
  bool flat = false;                         ///< the garment lies flat on the table
  bool grasped = false;                      ///< the hand holds the garment
  Vec3<Scalar> hand = Vec3<Scalar>::Zero();  ///< hand (grasp point) position, table frame
  /// hand rotation relative to its pose at grasp time (table frame): with `hand`, the pose a
  /// robot knows from its forward kinematics, or a hand tracker reports
  Eigen::Matrix<Scalar, 3, 3> hand_rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();
  std::vector<OpeningTruth<Scalar>> openings;  ///< per template opening
  SkeletonTruth<Scalar> skeleton;              ///< skeleton
};

/// @brief One simulated sensor frame: images, organized cloud and ground truth.
template <class Scalar>
struct Frame {
  int index = 0;                 ///< frame index
  Scalar time = Scalar(0);       ///< seconds
  DepthImage depth;              ///< registered depth with sensor noise, metres, NaN = missing
  ColorImage color;              ///< registered colour (with noise)
  LabelImage label;              ///< noise-free PixelLabel per pixel
  io::PointCloud<Scalar> cloud;  ///< organized cloud: depth back-projected, camera frame
  FrameTruth<Scalar> truth;      ///< ground truth
};

/// @brief A deterministic simulated scene: garment, cloth, hand, sensor and ground truth.
///
/// The same (category, scenario, seed, options) always gives the same frames. Frame 0 is the
/// state after construction; step() advances by one sensor frame and renders it.
/// @code
/// abcm::sim::Scenario<double> s("pants", "lift", 7);
/// for (int f = 0; f < 90; ++f) {
///   const auto frame = f == 0 ? s.render() : s.step();
///   // frame.cloud, frame.truth.openings[0].loop_camera, ...
/// }
/// @endcode
template <class Scalar>
class Scenario {
 public:
  /// @brief Loads the shipped template of `category` and sets the scene up.
  /// @throws std::invalid_argument for an unknown scenario; io errors for template files.
  Scenario(const std::string& category, const std::string& scenario, std::uint64_t seed,
           const ScenarioOptions<Scalar>& options = {})
      : Scenario(load_shipped_template<Scalar>(category, options.size, options.template_dir),
                 scenario, seed, options) {}

  /// @brief Sets the scene up from a given template.
  Scenario(const GarmentTemplate<Scalar>& garment, const std::string& scenario, std::uint64_t seed,
           const ScenarioOptions<Scalar>& options = {})
      : options_(options),
        name_(scenario),
        seed_(seed),
        template_(options.vary ? vary_template(garment, seed, options.variation) : garment),
        mesh_(make_garment_mesh(template_, options.mesh)),
        renderers_() {
    if (!(options.table_half_x > Scalar(0)) || !(options.table_half_y > Scalar(0)))
      throw std::invalid_argument("abcm::sim::Scenario: table extents must be > 0");
    const TableSettings<Scalar> table{options.table_half_x, options.table_half_y,
                                      options.background, seed + 17};
    renderers_.emplace_back(options.camera, table);
    for (const auto& c : options.extra_cameras)
      renderers_.emplace_back(c, table);
    bool known = false;
    for (const auto& n : scenario_names())
      known = known || n == scenario;
    if (!known)
      throw std::invalid_argument("abcm::sim::Scenario: unknown scenario '" + scenario +
                                  "' (flat, lift, cap, dress, robot)");
    if (options.steps_per_frame < 1 || !(options.frame_rate > Scalar(0)))
      throw std::invalid_argument("abcm::sim::Scenario: need frame_rate > 0, steps_per_frame >= 1");
    options_.cloth.time_step = Scalar(1) / (options.frame_rate * Scalar(options.steps_per_frame));
    setup();
  }

  /// The scenario name.
  const std::string& name() const { return name_; }
  /// The (varied) template in use.
  const GarmentTemplate<Scalar>& garment_template() const { return template_; }
  /// The garment mesh.
  const GarmentMesh<Scalar>& mesh() const { return mesh_; }
  /// The cloth (positions in the table frame).
  const Cloth<Scalar>& cloth() const { return *cloth_; }
  /// The camera of view 0 (ScenarioOptions::camera).
  const Camera<Scalar>& camera() const { return options_.camera; }
  /// The camera of view `view` (0 = ScenarioOptions::camera, then the extra cameras).
  const Camera<Scalar>& camera(std::size_t view) const { return renderers_.at(view).camera(); }
  /// Number of views (sensors): 1 + ScenarioOptions::extra_cameras.size().
  std::size_t view_count() const { return renderers_.size(); }
  /// The options (cloth.time_step set to the actual step).
  const ScenarioOptions<Scalar>& options() const { return options_; }
  /// Current frame index (0 after construction).
  int frame_index() const { return frame_; }
  /// Time of the current frame, seconds.
  Scalar time() const { return Scalar(frame_) / options_.frame_rate; }
  /// The hand trajectory of the scenario.
  const HandTrajectory<Scalar>& hand_trajectory() const { return trajectory_; }
  /// @brief The cloth, for a controller that grasps, moves and collides with it (scenario
  /// "robot"); the scripted scenarios drive it themselves.
  Cloth<Scalar>& mutable_cloth() { return *cloth_; }
  /// @brief Extra occluders (robot arms, a rod) rendered from now on with kLabelHand.
  void set_occluders(std::vector<ArmMesh<Scalar>> meshes) { occluders_ = std::move(meshes); }
  /// Garment colour (RGB in [0, 1]).
  const Vec3<Scalar>& garment_color() const { return albedo_; }

  /// @brief Simulates one sensor frame period (steps_per_frame cloth steps).
  void advance() {
    for (int s = 0; s < options_.steps_per_frame; ++s) {
      const Scalar t =
          (Scalar(frame_) + Scalar(s + 1) / Scalar(options_.steps_per_frame)) / options_.frame_rate;
      update_grasp(t);
      cloth_->step();
    }
    ++frame_;
  }

  /// @brief advance(), then render().
  Frame<Scalar> step() {
    advance();
    return render();
  }

  /// @brief Ground truth of the current state, camera-frame and image quantities for view
  /// `view`'s camera.
  FrameTruth<Scalar> ground_truth(std::size_t view = 0) const {
    FrameTruth<Scalar> gt;
    gt.frame = frame_;
    gt.time = time();
    gt.category = template_.category;
    const Points3<Scalar>& x = cloth_->positions();
    gt.flat = x.row(2).maxCoeff() < Scalar(0.012);
    gt.grasped = !cloth_->grasped().empty();
    gt.hand = hand_now_;
    gt.hand_rotation = hand_rotation_;
    const auto& cam = camera(view);
    for (std::size_t k = 0; k < mesh_.opening_loops.size(); ++k) {
      OpeningTruth<Scalar> o;
      o.name = template_.openings[k].name;
      o.entry = Index(k) == template_.entry_index();
      o.vertices = mesh_.opening_loops[k];
      o.loop_table.resize(3, Index(o.vertices.size()));
      for (std::size_t i = 0; i < o.vertices.size(); ++i)
        o.loop_table.col(Index(i)) = x.col(o.vertices[i]);
      o.loop_camera = cam.points_to_camera(o.loop_table);
      o.loop_image = cam.project_all(o.loop_camera);
      o.visible.assign(o.vertices.size(), 0);
      const auto& e = mesh_.opening_ends[k];
      o.image_segment[0] = cam.project(cam.to_camera(Vec3<Scalar>(x.col(e[0]))));
      o.image_segment[1] = cam.project(cam.to_camera(Vec3<Scalar>(x.col(e[1]))));
      o.segment_valid = gt.flat;
      o.opening_size = relative_opening_size(o.loop_table);
      gt.openings.push_back(std::move(o));
    }
    gt.skeleton.center = embedded(skeleton_center_);
    for (std::size_t b = 0; b < template_.branches.size(); ++b) {
      const auto& br = template_.branches[b];
      Points3<Scalar> pts(3, br.points.cols());
      for (Index i = 0; i + 1 < br.points.cols(); ++i)
        pts.col(i) = embedded(branch_points_[b][std::size_t(i)]);
      const Index k = template_.opening_index(br.opening);
      pts.col(br.points.cols() - 1) = mean_point(gt.openings[std::size_t(k)].loop_table);
      gt.skeleton.openings.push_back(br.opening);
      gt.skeleton.branches.push_back(pts);
    }
    return gt;
  }

  /// @brief Renders the current state as view `view`'s sensor sees it: depth, colour,
  /// labels, cloud and ground truth.
  Frame<Scalar> render(std::size_t view = 0) {
    Frame<Scalar> f;
    render(f, view);
    return f;
  }

  /// @brief Renders the current state as view `view`'s sensor sees it into `f`, reusing its
  /// image and cloud storage (the allocation-free form for a per-frame loop).
  /// @throws std::out_of_range for a view >= view_count().
  void render(Frame<Scalar>& f, std::size_t view = 0) {
    Renderer<Scalar>& renderer = renderers_.at(view);
    f.index = frame_;
    f.time = time();
    RenderBuffers& buf = buffers_;
    buf.depth.swap(f.depth);
    std::swap(buf.color, f.color);
    std::swap(buf.label, f.label);
    renderer.begin(buf);
    renderer.draw(buf, cloth_->positions(), mesh_.triangles, albedo_, kLabelGarment);
    const Scalar t = time();
    if (options_.show_hand && !trajectory_.keys.empty()) {
      const auto arm = make_arm_mesh<Scalar>(hand_now_, hand_now_ + shoulder_offset_);
      renderer.draw(buf, arm.vertices, arm.triangles, skin_, kLabelHand);
    }
    for (const auto& m : occluders_)
      renderer.draw(buf, m.vertices, m.triangles, skin_, kLabelHand);
    if (options_.crossing_arm) {
      const Scalar phase = std::fmod(t / Scalar(4), Scalar(1));
      const Vec3<Scalar> p(Scalar(-0.5) + phase, Scalar(-0.05), Scalar(0.22));
      const auto arm =
          make_arm_mesh<Scalar>(p, p + Vec3<Scalar>(Scalar(0.1), Scalar(0.7), Scalar(0.3)));
      renderer.draw(buf, arm.vertices, arm.triangles, skin_, kLabelHand);
    }
    f.truth = ground_truth(view);
    // visibility from the clean z-buffer (infinite where empty)
    const auto& k = renderer.camera().intrinsics;
    for (auto& o : f.truth.openings)
      for (Index i = 0; i < o.loop_image.cols(); ++i) {
        const Scalar u = o.loop_image(0, i), v = o.loop_image(1, i);
        if (!(u >= Scalar(-0.5) && v >= Scalar(-0.5) && u < Scalar(k.width) - Scalar(0.5) &&
              v < Scalar(k.height) - Scalar(0.5)))
          continue;
        const int px = static_cast<int>(std::lround(u)), py = static_cast<int>(std::lround(v));
        const float zb = buf.depth(py, px);
        o.visible[std::size_t(i)] = !(Scalar(zb) < o.loop_camera(2, i) - Scalar(0.01));
      }
    if (!options_.noise.enabled) renderer.finish(buf);  // the noise pass maps +inf to NaN too
    // view 0 keeps the noise of a single-sensor scene; every view has its own
    apply_kinect_noise(buf, options_.noise,
                       detail::mix64(seed_ * 7919ULL + std::uint64_t(frame_) +
                                     0x9E3779B97F4A7C15ULL * std::uint64_t(view)),
                       scratch_);
    buf.depth.swap(f.depth);
    std::swap(buf.color, f.color);
    std::swap(buf.label, f.label);
    if (options_.make_cloud) depth_to_cloud(f.depth, f.color, k, f.cloud);
  }

 private:
  void setup() {
    std::mt19937_64 rng(detail::mix64(seed_ + 101));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    static const Scalar colors[6][3] = {
        {Scalar(0.15), Scalar(0.25), Scalar(0.62)}, {Scalar(0.72), Scalar(0.14), Scalar(0.15)},
        {Scalar(0.20), Scalar(0.52), Scalar(0.26)}, {Scalar(0.58), Scalar(0.58), Scalar(0.62)},
        {Scalar(0.80), Scalar(0.62), Scalar(0.20)}, {Scalar(0.48), Scalar(0.26), Scalar(0.58)}};
    const auto* c = colors[rng() % 6];
    albedo_ = Vec3<Scalar>(c[0], c[1], c[2]);
    if (options_.garment_color) {  // drawn above all the same: the other draws stay as they are
      albedo_ = *options_.garment_color;
      if (!albedo_.allFinite() || albedo_.minCoeff() < Scalar(0) || albedo_.maxCoeff() > Scalar(1))
        throw std::invalid_argument("abcm::sim::Scenario: garment_color must be RGB in [0, 1]");
    }
    skin_ = Vec3<Scalar>(Scalar(0.86), Scalar(0.66), Scalar(0.54));
    // placement: template bounding-box centre to a random point near the table centre
    const Eigen::Matrix<Scalar, 2, 1> lo = template_.outline.rowwise().minCoeff();
    const Eigen::Matrix<Scalar, 2, 1> hi = template_.outline.rowwise().maxCoeff();
    const Eigen::Matrix<Scalar, 2, 1> mid = Scalar(0.5) * (lo + hi);
    const bool flat = name_ == "flat";
    const Scalar angle = flat ? Scalar(EIGEN_PI) * Scalar(u(rng)) : Scalar(0.25) * Scalar(u(rng));
    const Scalar ox = Scalar(0.04) * Scalar(u(rng)), oy = Scalar(0.04) * Scalar(u(rng));
    Eigen::Matrix<Scalar, 2, 2> rot;
    rot << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    place_ = [=](const Eigen::Matrix<Scalar, 2, 1>& p) {
      return Eigen::Matrix<Scalar, 2, 1>(rot * (p - mid) + Eigen::Matrix<Scalar, 2, 1>(ox, oy));
    };
    // slight smooth in-plane deformation (flat) on top of the rigid placement
    const Scalar amp = flat ? Scalar(0.006) : Scalar(0);
    const Scalar k1 = Scalar(6) + Scalar(3) * Scalar(u(rng)),
                 k2 = Scalar(6) + Scalar(3) * Scalar(u(rng));
    const Scalar p1 = Scalar(3) * Scalar(u(rng)), p2 = Scalar(3) * Scalar(u(rng));
    const Index nv = mesh_.vertex_count();
    Points3<Scalar> x(3, nv);
    const Scalar margin = options_.cloth.contact_margin;
    for (Index i = 0; i < nv; ++i) {
      Eigen::Matrix<Scalar, 2, 1> q = place_(mesh_.uv.col(i));
      q.x() += amp * std::sin(k1 * mesh_.uv(1, i) + p1);
      q.y() += amp * std::sin(k2 * mesh_.uv(0, i) + p2);
      x.col(i) << q.x(), q.y(), mesh_.rest(2, i) + margin;
    }
    cloth_ = std::make_unique<Cloth<Scalar>>(mesh_, x, options_.cloth);
    skeleton_center_ = locate(template_.skeleton_center);
    for (const auto& br : template_.branches) {
      std::vector<Embedding> e;
      for (Index i = 0; i + 1 < br.points.cols(); ++i)
        e.push_back(locate(br.points.col(i)));
      branch_points_.push_back(e);
    }
    shoulder_offset_ = Vec3<Scalar>(Scalar(0.35), Scalar(0.45), Scalar(0.55));
    build_trajectory(rng);
    hand_now_ =
        trajectory_.keys.empty() ? Vec3<Scalar>::Zero() : trajectory_.at(Scalar(0)).position;
  }

  /// A front-panel mesh point (grasp target) for a template point, table frame.
  Index nearest_front_vertex(const Eigen::Matrix<Scalar, 2, 1>& uv) const {
    Index best = 0;
    Scalar bd = std::numeric_limits<Scalar>::max();
    for (Index i = 0; i < mesh_.vertex_count(); ++i) {
      if (!mesh_.is_front[std::size_t(i)] || mesh_.is_seam[std::size_t(i)]) continue;
      const Scalar d = (mesh_.uv.col(i) - uv).squaredNorm();
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    return best;
  }

  void build_trajectory(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    trajectory_.keys.clear();
    if (name_ == "flat" || name_ == "robot") return;
    const Index entry = template_.entry_index();
    const auto& op = template_.openings[std::size_t(entry)];
    const Eigen::Matrix<Scalar, 2, 1> ta = template_.outline.col(op.from),
                                      tb = template_.outline.col(op.to);
    const Eigen::Matrix<Scalar, 2, 1> m = Scalar(0.5) * (ta + tb);
    Eigen::Matrix<Scalar, 2, 1> inward = template_.skeleton_center - m;
    if (inward.norm() < Scalar(1e-6)) inward = Eigen::Matrix<Scalar, 2, 1>(0, -1);
    inward.normalize();
    Eigen::Matrix<Scalar, 2, 1> target = m;
    if (name_ == "lift") {
      target = m + Scalar(0.04) * inward;
    } else if (name_ == "dress") {
      target = m + Scalar(0.02) * inward;
    } else {  // cap: the crown, the outline point farthest from the entry opening
      Scalar far = -1;
      for (Index i = 0; i < template_.outline.cols(); ++i) {
        const Scalar d = (template_.outline.col(i) - m).norm();
        if (d > far) {
          far = d;
          target = template_.outline.col(i);
        }
      }
      target += Scalar(0.025) * (template_.skeleton_center - target).normalized();
    }
    const Index gv = nearest_front_vertex(target);
    grasp_uv_ = mesh_.uv.col(gv);
    const Vec3<Scalar> g = cloth_->positions().col(gv);
    // grasped patch: front-panel vertices within 1.5 cm (in the template plane)
    grasp_vertices_.clear();
    for (Index i = 0; i < mesh_.vertex_count(); ++i)
      if (mesh_.is_front[std::size_t(i)] && !mesh_.is_seam[std::size_t(i)] &&
          (mesh_.uv.col(i) - grasp_uv_).norm() < Scalar(0.015))
        grasp_vertices_.push_back(i);
    if (grasp_vertices_.empty()) grasp_vertices_.push_back(gv);
    const Vec3<Scalar> approach = g + Vec3<Scalar>(Scalar(0.12), Scalar(0.10), Scalar(0.30));
    auto key = [&](Scalar t, const Vec3<Scalar>& p, Scalar yaw = Scalar(0)) {
      trajectory_.keys.push_back({t, p, yaw});
    };
    grasp_time_ = Scalar(10) / Scalar(30);
    key(Scalar(0), approach);
    key(grasp_time_, g);
    if (name_ == "lift") {
      const Scalar hgt = Scalar(0.22) + Scalar(0.05) * Scalar(u(rng));
      const Vec3<Scalar> up = g + Vec3<Scalar>(Scalar(0), Scalar(0), hgt);
      const Vec3<Scalar> moved =
          up + Vec3<Scalar>(Scalar(0.12) * Scalar(u(rng)), Scalar(0.08) * Scalar(u(rng)),
                            Scalar(0.03) * Scalar(u(rng)));
      key(Scalar(0.5), g);
      key(Scalar(1.5), up);
      key(Scalar(2.5), moved);
      key(Scalar(3.2), moved + Vec3<Scalar>(Scalar(0.04), Scalar(-0.03), Scalar(0.02)));
      key(Scalar(4.0), moved);
    } else if (name_ == "cap") {
      const Scalar hgt = Scalar(0.25) + Scalar(0.04) * Scalar(u(rng));
      const Vec3<Scalar> up = g + Vec3<Scalar>(Scalar(0), Scalar(0), hgt);
      key(Scalar(0.5), g);
      key(Scalar(1.4), up);
      const Scalar r = Scalar(0.08) + Scalar(0.03) * Scalar(u(rng));
      for (int i = 1; i <= 8; ++i) {  // a circle with a twist of the wrist
        const Scalar a = Scalar(2 * EIGEN_PI) * Scalar(i) / Scalar(8);
        key(Scalar(1.4) + Scalar(0.3) * Scalar(i),
            up + Vec3<Scalar>(r * (std::cos(a) - Scalar(1)), r * std::sin(a), Scalar(0)),
            Scalar(0.6) * std::sin(a));
      }
      key(Scalar(4.4), up + Vec3<Scalar>(Scalar(0), Scalar(0), Scalar(-0.1)));
    } else {  // dress
      const Scalar hgt = Scalar(0.12) + Scalar(0.02) * Scalar(u(rng));
      // lift 12 cm while pulling the grasp 6 cm away from the waist, into the garment: the
      // front rim rises and stays taut, the back rim stays on the table, and the waist opens
      // (S about 0.5, as the paper's robot aims for)
      const Eigen::Matrix<Scalar, 2, 1> out2 =
          place_(target - Scalar(0.01) * inward) - place_(target);
      const Vec3<Scalar> back = Vec3<Scalar>(out2.x(), out2.y(), Scalar(0)).normalized();
      const Vec3<Scalar> lifted =
          g + Scalar(-0.06) * back + Vec3<Scalar>(Scalar(0), Scalar(0), hgt);
      key(Scalar(0.5), g);
      key(Scalar(2.0), lifted);
      if (options_.slip) {
        const Scalar ts = Scalar(options_.slip_frame) / options_.frame_rate;
        key(ts, lifted);
        key(ts + Scalar(0.7), lifted + Vec3<Scalar>(Scalar(0), Scalar(0), Scalar(0.08)));
        slip_time_ = ts;
      }
    }
  }

  void update_grasp(Scalar t) {
    if (trajectory_.keys.empty()) return;
    const auto k = trajectory_.at(t);
    hand_now_ = k.position;
    const bool holding =
        t >= grasp_time_ && !(options_.slip && name_ == "dress" && t >= slip_time_);
    if (holding && cloth_->grasped().empty() && !released_)
      cloth_->grasp(grasp_vertices_, hand_now_);
    if (!holding && !cloth_->grasped().empty()) {
      cloth_->release();
      released_ = true;
    }
    hand_rotation_ = Eigen::AngleAxis<Scalar>(k.yaw, Vec3<Scalar>::UnitZ()).toRotationMatrix();
    cloth_->set_hand(hand_now_, hand_rotation_);
  }

  /// Barycentric embedding of a template point in the front/back triangle pair holding it.
  struct Embedding {
    std::array<Index, 3> front{}, back{};
    Vec3<Scalar> weights = Vec3<Scalar>::Zero();
  };

  Embedding locate(const Eigen::Matrix<Scalar, 2, 1>& p) const {
    Embedding best;
    Scalar best_min = -std::numeric_limits<Scalar>::max();
    for (std::size_t t = 0; t + 1 < mesh_.triangles.size(); t += 2) {
      const auto& tr = mesh_.triangles[t];
      const Eigen::Matrix<Scalar, 2, 1> a = mesh_.uv.col(tr[0]), b = mesh_.uv.col(tr[1]),
                                        c = mesh_.uv.col(tr[2]);
      const Scalar den = (b - a).x() * (c - a).y() - (c - a).x() * (b - a).y();
      if (!(std::abs(den) > Scalar(1e-14))) continue;
      const Scalar w1 = ((p - a).x() * (c - a).y() - (c - a).x() * (p - a).y()) / den;
      const Scalar w2 = ((b - a).x() * (p - a).y() - (p - a).x() * (b - a).y()) / den;
      const Scalar w0 = Scalar(1) - w1 - w2;
      const Scalar mn = std::min({w0, w1, w2});
      if (mn > best_min) {
        best_min = mn;
        const auto& bk = mesh_.triangles[t + 1];  // (back(a), back(c), back(b))
        best.front = tr;
        best.back = {bk[0], bk[2], bk[1]};
        best.weights = Vec3<Scalar>(w0, w1, w2).cwiseMax(Scalar(0));
        best.weights /= best.weights.sum();
      }
    }
    return best;
  }

  Vec3<Scalar> embedded(const Embedding& e) const {
    const Points3<Scalar>& x = cloth_->positions();
    Vec3<Scalar> p = Vec3<Scalar>::Zero();
    for (int k = 0; k < 3; ++k)
      p += Scalar(0.5) * e.weights[k] *
           (x.col(e.front[std::size_t(k)]) + x.col(e.back[std::size_t(k)]));
    return p;
  }

  ScenarioOptions<Scalar> options_;
  std::string name_;
  std::uint64_t seed_;
  GarmentTemplate<Scalar> template_;
  GarmentMesh<Scalar> mesh_;
  std::vector<Renderer<Scalar>> renderers_;  // one per view
  std::unique_ptr<Cloth<Scalar>> cloth_;
  std::function<Eigen::Matrix<Scalar, 2, 1>(const Eigen::Matrix<Scalar, 2, 1>&)> place_;
  Vec3<Scalar> albedo_, skin_, shoulder_offset_, hand_now_ = Vec3<Scalar>::Zero();
  Eigen::Matrix<Scalar, 3, 3> hand_rotation_ = Eigen::Matrix<Scalar, 3, 3>::Identity();
  HandTrajectory<Scalar> trajectory_;
  std::vector<Index> grasp_vertices_;
  Eigen::Matrix<Scalar, 2, 1> grasp_uv_ = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Scalar grasp_time_ = Scalar(0), slip_time_ = std::numeric_limits<Scalar>::max();
  bool released_ = false;
  Embedding skeleton_center_;
  std::vector<std::vector<Embedding>> branch_points_;
  int frame_ = 0;
  RenderBuffers buffers_;
  std::vector<std::uint8_t> scratch_;
  std::vector<ArmMesh<Scalar>> occluders_;
};

/// Double-precision scenario.
using Scenariod = Scenario<double>;
/// Single-precision scenario.
using Scenariof = Scenario<float>;

}  // namespace abcm::sim
