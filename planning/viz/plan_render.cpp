#include "planning/viz/plan_render.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "core/image/canvas.hpp"
#include "core/viz/bev_render.hpp"

namespace occloop {

namespace {

// Candidates by total cost: colour from the 5th to the 95th percentile of the scored ones,
// cheapest drawn last; those not scored (NaN total: pruned, or not allowed under pruning) in grey
// beneath them, faint where the command did not allow them.
void drawCandidates(Canvas& canvas, const BevView& view, const Plan& plan, int max_drawn) {
  const CandidateSet& c = plan.candidates;
  const int n = c.size();
  if (n == 0 || plan.costs.total.size() != static_cast<std::size_t>(n)) return;
  const std::vector<float>& total = plan.costs.total;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto first_scored = std::stable_partition(order.begin(), order.end(), [&](int i) { return std::isnan(total[i]); });
  std::sort(first_scored, order.end(), [&](int a, int b2) { return total[a] > total[b2]; });
  std::vector<float> sorted;
  for (auto it = first_scored; it != order.end(); ++it) sorted.push_back(total[*it]);
  std::sort(sorted.begin(), sorted.end());
  const int m = static_cast<int>(sorted.size());
  const float lo = m ? sorted[m / 20] : 0.f, hi = m ? std::max(sorted[(19 * m) / 20], lo + 1e-6f) : 1.f;
  std::vector<bool> allowed(n, false);
  for (int i : plan.allowed) allowed[i] = true;
  const int stride = std::max(1, n / std::max(1, max_drawn));
  for (int r = 0; r < n; r += stride) {
    const int i = order[r];
    std::vector<Eigen::Vector2d> pts = {view.toPixel({0, 0})};
    for (int k = 0; k < c.steps; ++k) pts.push_back(view.toPixel({c.x[c.index(i, k)], c.y[c.index(i, k)]}));
    if (std::isnan(total[i])) {  // not scored: pruned (allowed) or not allowed
      canvas.polyline(pts, {150, 150, 150}, allowed[i] ? 0.9 : 0.6, false, allowed[i] ? 0.35 : 0.15);
      continue;
    }
    const double t = std::clamp((total[i] - lo) / (hi - lo), 0.f, 1.f);
    canvas.polyline(pts, heightColor(t), allowed[i] ? 1.2 : 0.6, false, allowed[i] ? 0.55 : 0.15);
  }
}

constexpr std::size_t kTermsPerLine = 7;  // the chosen candidate's cost terms in the legend

int termLines(const Plan& plan) {
  return static_cast<int>(std::max<std::size_t>(1, (plan.costs.terms.size() + kTermsPerLine - 1) / kTermsPerLine));
}
int legendHeight(const Plan& plan) { return 64 + 16 * termLines(plan); }

// Below the BEV (`size` pixels): the lines' meaning, the cost scale, the chosen candidate and its
// cost terms.
void drawLegend(Canvas& canvas, const Plan& plan, int size) {
  const double y0 = size + 20;
  canvas.fillRect(0, size, size, legendHeight(plan), {255, 255, 255});
  canvas.line({10, y0}, {40, y0}, {220, 30, 30}, 6.0);
  canvas.text(46, y0 + 4, "selected (argmin)", {0, 0, 0}, 12);
  canvas.line({190, y0}, {220, y0}, {20, 170, 240}, 2.0);
  canvas.text(226, y0 + 4, "refined", {0, 0, 0}, 12);
  canvas.text(300, y0 + 4, "candidate cost", {0, 0, 0}, 12);
  const double bar = 395;
  canvas.text(bar, y0 + 4, "low", {0, 0, 0}, 11);
  for (int k = 0; k < 100; ++k) canvas.fillRect(bar + 24 + k * 1.2, y0 - 6, 1.3, 12, heightColor(k / 99.0));
  canvas.text(bar + 148, y0 + 4, "high", {0, 0, 0}, 11);
  canvas.text(bar + 24, y0 + 19, "faint: not allowed by the command; grey: pruned (not scored in full)", {90, 90, 90}, 10);
  if (plan.chosen >= 0) {
    canvas.text(10, y0 + 36,
                fmt::format("chosen #{} of {} candidates ({} allowed, {} scored in full), total cost {:.2f}", plan.chosen,
                            plan.candidates.size(), plan.allowed.size(), plan.costs.scored, plan.costs.total[plan.chosen]),
                {0, 0, 0}, 11);
    const int term_lines = termLines(plan);
    std::vector<std::string> lines(term_lines);
    for (std::size_t t = 0; t < plan.costs.terms.size(); ++t) {
      std::string& line = lines[t / kTermsPerLine];
      line += fmt::format("{}{} {:.2f}", line.empty() ? "" : "   ", plan.costs.terms[t], plan.costs.values[t][plan.chosen]);
    }
    for (int l = 0; l < term_lines; ++l) canvas.text(10, y0 + 54 + 16 * l, lines[l], {0, 0, 0}, 11);
  }
}

}  // namespace

ImageRGB renderPlan(const PlanningInput& input, const Plan& plan, const std::string& title,
                    const PlanRenderOptions& options) {
  BevView view;
  view.half_range_m = options.half_range_m;
  view.pixels_per_m = options.pixels_per_m;
  const int size = view.size();
  ImageRGB img(size, size + legendHeight(plan), {255, 255, 255});
  const BevLayers& b = input.bev;
  const BevGridSpec& g = b.grid;
  // Layers, cell by cell: off-road grey, road white, dividers yellow, future obstacles faint red,
  // obstacles at t = 0 dark.
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const std::int64_t c = g.flatIndex(i, j);
      Rgb color = b.drivable[c] >= 0.5f ? Rgb{245, 245, 245} : Rgb{200, 200, 200};
      if (b.lane_divider[c] >= 0.5f) color = {235, 200, 40};
      float future = 0;
      for (int k = 1; k < b.steps; ++k) future = std::max(future, b.obstacleLayer(k)[c]);
      if (future > 0) {
        color = {static_cast<std::uint8_t>(255 - 40 * future), static_cast<std::uint8_t>(255 - 150 * future),
                 static_cast<std::uint8_t>(255 - 150 * future)};
      }
      const float now = b.obstacleLayer(0)[c];
      if (now > 0) {
        const auto v = static_cast<std::uint8_t>(200 * (1 - now));
        color = {v, v, v};
      }
      const Eigen::Vector2d centre = g.centerOf(i, j);
      const Eigen::Vector2d p0 = view.toPixel(centre + Eigen::Vector2d(g.resolution / 2, g.resolution / 2));
      const Eigen::Vector2d p1 = view.toPixel(centre - Eigen::Vector2d(g.resolution / 2, g.resolution / 2));
      for (int y = std::max(0, int(p0.y())); y < std::min(size, int(std::ceil(p1.y()))); ++y) {
        for (int x = std::max(0, int(p0.x())); x < std::min(size, int(std::ceil(p1.x()))); ++x) img.set(x, y, color);
      }
    }
  }
  Canvas canvas(img);
  drawCandidates(canvas, view, plan, options.max_candidates_drawn);
  auto drawTrajectory = [&](const Trajectory& t, Rgb color, double width, bool outline) {
    if (t.points.empty()) return;
    std::vector<Eigen::Vector2d> pts = {view.toPixel({0, 0})};
    for (const auto& p : t.points) pts.push_back(view.toPixel({p.x, p.y}));
    if (outline) canvas.polyline(pts, {0, 0, 0}, width + 2.0);
    canvas.polyline(pts, color, width);
    for (const auto& p : pts) canvas.circle(p, 0.8 * width, color);
  };
  // The refined trajectory is drawn thinner on top, so the selected one shows around it.
  drawTrajectory(plan.selected, {220, 30, 30}, 6.0, true);
  drawTrajectory(plan.trajectory, {20, 170, 240}, 2.0, false);
  drawBevBoxes(canvas, view, input.boxes, 1.5);
  drawBevDecorations(canvas, view, title);

  drawLegend(canvas, plan, size);
  return canvas.toImage();
}

}  // namespace occloop
