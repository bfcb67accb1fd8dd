#include "planning/refine/refiner.hpp"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <cmath>

namespace occloop {
namespace {

class NoRefiner : public Refiner {
 public:
  std::string name() const override { return "none"; }
  Trajectory refine(CostContext&, const Trajectory& selected, float) const override { return selected; }
};

struct StayResidual {
  StayResidual(double x, double y, double w) : x_(x), y_(y), w_(w) {}
  template <class T>
  bool operator()(const T* p, T* r) const {
    r[0] = w_ * (p[0] - T(x_));
    r[1] = w_ * (p[1] - T(y_));
    return true;
  }
  double x_, y_, w_;
};

// Third difference of four consecutive positions (fixed ones passed as constants).
struct JerkResidual {
  JerkResidual(double w) : w_(w) {}
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, const T* d, T* r) const {
    for (int i = 0; i < 2; ++i) r[i] = w_ * (d[i] - 3.0 * c[i] + 3.0 * b[i] - a[i]);
    return true;
  }
  double w_;
};

// Change of heading between the segments a->b and b->c.
struct CurvatureResidual {
  CurvatureResidual(double w) : w_(w) {}
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    using std::atan2;
    const T h1 = atan2(b[1] - a[1], b[0] - a[0]);
    const T h2 = atan2(c[1] - b[1], c[0] - b[0]);
    T d = h2 - h1;
    if (d > T(M_PI)) d -= T(2 * M_PI);
    if (d < T(-M_PI)) d += T(2 * M_PI);
    r[0] = w_ * d;
    return true;
  }
  double w_;
};

// Occupancy of one BEV layer under the footprint centre, interpolated.
struct SafetyResidual {
  SafetyResidual(const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>& occ, const BevGridSpec& g, double ahead,
                 double w)
      : occ_(occ), g_(g), ahead_(ahead), w_(w) {}
  template <class T>
  bool operator()(const T* prev, const T* p, T* r) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    const T heading = atan2(p[1] - prev[1], p[0] - prev[0]);
    const T cx = p[0] + ahead_ * cos(heading), cy = p[1] + ahead_ * sin(heading);
    // Grid2D rows are j (y), columns i (x); cell centres at integer coordinates.
    const T row = (cy - g_.min_y) / g_.resolution - 0.5, col = (cx - g_.min_x) / g_.resolution - 0.5;
    T value;
    occ_.Evaluate(row, col, &value);
    r[0] = w_ * value;
    return true;
  }
  const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>& occ_;
  BevGridSpec g_;
  double ahead_, w_;
};

class CeresRefiner : public Refiner {
 public:
  explicit CeresRefiner(CeresRefinerParams p) : p_(p) {}
  std::string name() const override { return "ceres"; }

  Trajectory refine(CostContext& ctx, const Trajectory& sel, float initial_speed) const override {
    const int n = static_cast<int>(sel.size());
    if (n < 2) return sel;
    const double dt = sel.points[0].t;
    // Positions: two fixed ones before the trajectory (t = -dt and 0), then the free poses.
    std::vector<std::array<double, 2>> pts(n + 2);
    pts[0] = {-initial_speed * dt, 0.0};
    pts[1] = {0.0, 0.0};
    for (int k = 0; k < n; ++k) pts[k + 2] = {sel.points[k].x, sel.points[k].y};
    const double travelled = std::hypot(sel.points.back().x, sel.points.back().y);
    const bool moving = travelled > 0.5;

    ceres::Problem problem;
    for (int k = 0; k < n; ++k) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StayResidual, 2, 2>(
                                   new StayResidual(sel.points[k].x, sel.points[k].y, std::sqrt(p_.stay_weight))),
                               nullptr, pts[k + 2].data());
    }
    for (int k = 0; k + 3 < n + 2; ++k) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<JerkResidual, 2, 2, 2, 2, 2>(
                                   new JerkResidual(std::sqrt(p_.jerk_weight))),
                               nullptr, pts[k].data(), pts[k + 1].data(), pts[k + 2].data(), pts[k + 3].data());
    }
    std::vector<std::unique_ptr<ceres::Grid2D<float, 1>>> grids;
    std::vector<std::unique_ptr<ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>>> interps;
    if (moving) {
      for (int k = 0; k + 2 < n + 2; ++k) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CurvatureResidual, 1, 2, 2, 2>(
                                     new CurvatureResidual(std::sqrt(p_.curvature_weight))),
                                 nullptr, pts[k].data(), pts[k + 1].data(), pts[k + 2].data());
      }
      const BevGridSpec& g = ctx.grid();
      for (int k = 0; k < n; ++k) {
        const float* layer = ctx.input().bev.obstacleLayer(ctx.layerOf(k, dt));
        grids.push_back(std::make_unique<ceres::Grid2D<float, 1>>(layer, 0, g.ny, 0, g.nx));
        interps.push_back(std::make_unique<ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>>(*grids.back()));
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<SafetyResidual, 1, 2, 2>(new SafetyResidual(
                *interps.back(), g, ctx.footprint().center_ahead_of_rear_axle, std::sqrt(p_.safety_weight))),
            nullptr, pts[k + 1].data(), pts[k + 2].data());
      }
    }
    problem.SetParameterBlockConstant(pts[0].data());
    problem.SetParameterBlockConstant(pts[1].data());
    ceres::Solver::Options options;
    options.max_num_iterations = p_.max_iterations;
    options.linear_solver_type = ceres::DENSE_QR;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);

    Trajectory out = sel;
    for (int k = 0; k < n; ++k) {
      const auto& p = pts[k + 2];
      const auto& prev = pts[k + 1];
      const double seg = std::hypot(p[0] - prev[0], p[1] - prev[1]);
      out.points[k].x = p[0];
      out.points[k].y = p[1];
      out.points[k].v = seg / dt;
      out.points[k].yaw = seg > 1e-3 ? std::atan2(p[1] - prev[1], p[0] - prev[0]) : (k ? out.points[k - 1].yaw : 0.0);
    }
    return out;
  }

 private:
  CeresRefinerParams p_;
};

}  // namespace

Registry<RefinerFactory>& refinerRegistry() {
  static Registry<RefinerFactory> registry("refiner");
  return registry;
}

void registerBuiltinRefiners() {
  auto& r = refinerRegistry();
  r.add("none", [](const RefinerSpec&) { return std::make_unique<NoRefiner>(); });
  r.add("ceres", [](const RefinerSpec& s) { return std::make_unique<CeresRefiner>(s.ceres); });
}

std::unique_ptr<Refiner> makeRefiner(const RefinerSpec& spec) {
  registerBuiltinRefiners();
  return refinerRegistry().get(spec.name)(spec);
}

std::vector<std::string> refinerNames() {
  registerBuiltinRefiners();
  return refinerRegistry().names();
}

}  // namespace occloop
