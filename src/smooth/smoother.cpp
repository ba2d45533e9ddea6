#include "chargenav/smooth/smoother.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/smooth/curvature_limit.hpp"
#include "smoother_impl.hpp"

namespace chargenav {

namespace smoother_detail {

namespace {
/// The control index with the largest Bernstein weight at t, kept interior.
int dominant_index(int n, double t) {
  return std::clamp(static_cast<int>(std::floor((n + 1) * t)), 1, n - 1);
}
}  // namespace

SmoothResult Smoother::run(std::span<const Vec2> grid_path) {
  const auto t0 = std::chrono::steady_clock::now();
  SmoothResult res;
  res.kappa_max = kappa_max_;
  // NB: the checks read clearances capped at cap_m_ (enough for every requirement);
  // a path that stays farther than the cap everywhere has its exact minimum
  // measured here, so a reported figure is never the cap.
  auto exact_min = [&](const std::vector<Vec2>& p) {
    if (p.size() == 1) return cq_.point(p[0]);
    double m = kInf;
    for (std::size_t i = 1; i < p.size(); ++i) m = std::min(m, cq_.segment(p[i - 1], p[i]));
    return m;
  };
  auto finish = [&]() -> SmoothResult {
    if (res.min_centre_distance_m >= cap_m_ && !res.path.empty()) res.min_centre_distance_m = exact_min(res.path);
    if (res.input_min_centre_distance_m >= cap_m_ && !in_.empty()) res.input_min_centre_distance_m = exact_min(in_);
    res.robot_radius_m = opt_.robot_radius_m;
    res.min_clearance_m = res.min_centre_distance_m - opt_.robot_radius_m;
    res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(res);
  };
  auto fallback = [&](std::string why) -> SmoothResult {
    res.status = SmoothStatus::fallback_input;
    res.message = "fallback_input: " + why + "; returning the input path unchanged";
    res.path.assign(grid_path.begin(), grid_path.end());
    res.pieces.clear();
    res.length_m = res.input_length_m;
    res.min_centre_distance_m = res.input_min_centre_distance_m;
    res.max_curvature = 0.0;
    res.max_tangent_jump_rad = 0.0;
    for (std::size_t i = 1; i + 1 < res.path.size(); ++i)
      res.max_tangent_jump_rad = std::max(res.max_tangent_jump_rad, turn_angle(res.path[i - 1], res.path[i], res.path[i + 1]));
    return finish();
  };

  // 1. Input: de-duplicated nodes, legs, their exact clearance.
  in_ = dedup_path(grid_path);
  const int n_in = static_cast<int>(in_.size());
  if (n_in < 2) {
    res.status = SmoothStatus::trivial;
    res.path = in_;
    res.min_centre_distance_m = pt_clear(in_.front());
    res.input_min_centre_distance_m = res.min_centre_distance_m;
    return finish();
  }
  in_clear_.resize(static_cast<std::size_t>(n_in) - 1);
  in_cum_.assign(static_cast<std::size_t>(n_in), 0.0);
  res.input_min_centre_distance_m = kInf;
  for (std::size_t i = 0; i + 1 < in_.size(); ++i) {
    in_clear_[i] = seg_clear(in_[i], in_[i + 1]);
    in_cum_[i + 1] = in_cum_[i] + distance(in_[i], in_[i + 1]);
    res.input_min_centre_distance_m = std::min(res.input_min_centre_distance_m, in_clear_[i]);
  }
  res.input_length_m = in_cum_.back();
  res.fine_grid = fine_;
  // 1b. The polygon (fine grids: the simplified vertex path).
  res.simplified = mode_ == CollinearNodes::simplify;
  build_polygon(res.simplified);

  // 2. Build, verify, repair (bounded rounds).
  std::vector<Chunk> chunks = initial_chunks();
  cap_orders(chunks);
  const int n = static_cast<int>(nodes_.size());
  res.segmentation = segment_path(nodes_, {opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test});
  res.polygon = nodes_;
  res.polygon_input_node = node_in_;
  shrink_.assign(static_cast<std::size_t>(n), 1.0);
  std::vector<Piece> pieces;
  bool last_resort = false;
  for (int round = 0;; ++round) {
    res.repair_rounds = round;
    pieces = build_pieces(chunks);
    bool all_good = true;
    for (Piece& p : pieces) {
      check_piece(p);
      const bool curv_fail = p.pub.kind == PieceKind::bezier && !p.pub.curvature_ok && opt_.split_on_curvature_failure;
      if (!p.safe || curv_fail || p.too_long) all_good = false;
    }
    if (all_good) break;
    if (last_resort) {
      // Curvature failures of curves that could not be split are acceptable
      // (reported); unsafe pieces are not.
      bool unsafe = false;
      for (const Piece& p : pieces) unsafe = unsafe || !p.safe;
      if (!unsafe) break;
      for (const Piece& p : pieces)
        if (!p.safe) {
          std::ostringstream os;
          os << "piece " << to_string(p.pub.kind) << " over nodes " << p.pub.first_node << ".." << p.pub.last_node
             << " keeps only " << p.pub.clearance_m << " m of the required " << p.pub.required_clearance_m
             << " m after " << round << " repair rounds";
          return fallback(os.str());
        }
    }
    // 3. Repairs: split failing curves at their worst node, shrink failing fillets by kShrinkStep.
    const bool out_of_rounds = round >= opt_.max_repair_iterations;
    std::vector<Chunk> next;
    std::size_t pi = 0;
    bool changed = false;
    for (const Chunk& c : chunks) {
      // Find this chunk's piece (pieces are in chunk order, fillets between).
      while (pi < pieces.size() && !(pieces[pi].pub.kind != PieceKind::fillet && pieces[pi].pub.first_node == c.first)) ++pi;
      const Piece& p = pieces[pi];
      const bool fail = !p.safe || p.too_long || (c.curve && !p.pub.curvature_ok && opt_.split_on_curvature_failure);
      if (!c.curve || !fail) {
        next.push_back(c);
        continue;
      }
      changed = true;
      if (out_of_rounds) {
        add_chunks(c.first, c.last, true, next);  // last resort: the filleted polygon
        continue;
      }
      const int nn = static_cast<int>(p.ctrl_nodes.size()) - 1;
      int di = dominant_index(nn, p.worst_u);
      if (mode_ == CollinearNodes::simplify) {
        // Fine grids: the simplified polygon's legs are short, so among the
        // dominant node and its two neighbours on each side, split where the
        // fillet fits best (room / needed tangent length; a node without a turn
        // needs no fillet at all); ties go to the dominant node.
        double best = -1.0;
        int pick = di;
        for (int i = std::max(1, di - 2); i <= std::min(nn - 1, di + 2); ++i) {
          const int k = p.ctrl_nodes[static_cast<std::size_t>(i)];
          const double th = turn_at(k);
          const double need = th <= kNoTurn ? 0.0 : fillet_r_ * std::tan(0.5 * th);
          const double room = 0.5 * std::min(leg_len_[static_cast<std::size_t>(k) - 1], leg_len_[static_cast<std::size_t>(k)]);
          const double score = need > 0.0 ? room / need : kInf;
          if (score > best || (score == best && std::abs(i - di) < std::abs(pick - di))) {
            best = score;
            pick = i;
          }
        }
        di = pick;
      }
      const int k = p.ctrl_nodes[static_cast<std::size_t>(di)];
      add_chunks(c.first, k, is_straight(nodes_, c.first, k, {opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test}), next);
      add_chunks(k, c.last, is_straight(nodes_, k, c.last, {opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test}), next);
    }
    for (const Piece& p : pieces)
      if (p.pub.kind == PieceKind::fillet && !p.safe) {
        double& s = shrink_[static_cast<std::size_t>(p.pub.first_node)];
        if (s > kMinShrink) {
          s *= kShrinkStep;
          changed = true;
        }
      }
    for (const Piece& p : pieces)
      if (p.pub.kind == PieceKind::line && !p.safe) {
        std::ostringstream os;
        os << "the input leg stretch of nodes " << p.pub.first_node << ".." << p.pub.last_node
           << " failed its own clearance check (" << p.pub.clearance_m << " < " << p.pub.required_clearance_m << ")";
        return fallback(os.str());
      }
    chunks = std::move(next);
    if (out_of_rounds || !changed) last_resort = true;
  }

  // 4. Merge: sample the pieces uniformly in arc length over the whole path.
  std::vector<double> piece_s{0.0};
  for (const Piece& p : pieces) piece_s.push_back(piece_s.back() + p.pub.length_m);
  const double total = piece_s.back();
  const int m = std::max(1, static_cast<int>(std::ceil(total / opt_.sample_step_m - 1e-9)));
  res.sample_spacing_m = total / m;
  std::vector<Vec2> tangents;
  std::vector<int> owner;
  res.path.reserve(static_cast<std::size_t>(m) + 1);
  std::size_t cur = 0;
  for (int i = 0; i <= m; ++i) {
    const double s = (i == m) ? total : res.sample_spacing_m * i;
    // NB: zero-length pieces (a line fully used by its fillets) own no sample:
    // their tangent is undefined.
    while (cur + 1 < pieces.size() && (s > piece_s[cur + 1] || pieces[cur].pub.length_m <= 0.0)) ++cur;
    const SmoothPiece& q = pieces[cur].pub;
    const double ls = std::clamp(s - piece_s[cur], 0.0, q.length_m);
    const double u = q.length_m > 0.0 ? ls / q.length_m : 0.0;
    if (q.kind == PieceKind::bezier) {
      const CurveGeom& g = *pieces[cur].geom;
      const double t = g.table().parameter_at(ls);
      res.path.push_back(g.bez.point(t));
      tangents.push_back(g.bez.tangent(t));
    } else {
      res.path.push_back(piece_point(q, u));
      tangents.push_back(piece_tangent(q, u));
    }
    owner.push_back(static_cast<int>(cur));
  }
  res.path.front() = in_.front();
  res.path.back() = in_.back();

  // 5. Verify the merged path: clearance at every sample against its piece's
  //    requirement, the curvature of every piece, the tangent continuity.
  // NB: a chord's clearance bounds its end points' from below, so a sample's own
  //    point query is only needed when neither of its chords already meets its
  //    piece's requirement (half the queries of the old point-and-chord check).
  res.min_centre_distance_m = kInf;
  const std::size_t ns = res.path.size();
  std::vector<double> chord(ns, kInf);  // chord[i]: clearance of [path[i-1], path[i]]
  for (std::size_t i = 1; i < ns; ++i) {
    const double c = seg_clear(res.path[i - 1], res.path[i]);
    chord[i] = c;
    res.min_centre_distance_m = std::min(res.min_centre_distance_m, c);
    const double need = std::min(pieces[static_cast<std::size_t>(owner[i])].pub.required_clearance_m,
                                 pieces[static_cast<std::size_t>(owner[i - 1])].pub.required_clearance_m);
    if (c < need - opt_.clearance_tol_m) {
      std::ostringstream os;
      os << "merged-path verification: the chord ending at sample " << i << " keeps " << c << " m < " << need << " m";
      return fallback(os.str());
    }
  }
  for (std::size_t i = 0; i < ns; ++i) {
    const SmoothPiece& q = pieces[static_cast<std::size_t>(owner[i])].pub;
    const double need = q.required_clearance_m - opt_.clearance_tol_m;
    const bool covered = (i > 0 && chord[i] >= need) || (i + 1 < ns && chord[i + 1] >= need);
    if (!covered && pt_clear(res.path[i]) < need) {
      std::ostringstream os;
      os << "merged-path verification: sample " << i << " violates the clearance of its " << to_string(q.kind) << " piece";
      return fallback(os.str());
    }
  }
  if (res.path.size() == 1) res.min_centre_distance_m = pt_clear(res.path[0]);
  res.max_curvature = 0.0;
  for (const Piece& p : pieces) {
    res.max_curvature = std::max(res.max_curvature, p.pub.max_curvature);
    if (p.pub.kind == PieceKind::bezier) {
      ++res.curve_count;
      res.max_order = std::max(res.max_order, static_cast<int>(p.pub.control.size()) - 1);
    }
  }
  for (std::size_t i = 1; i < tangents.size(); ++i) {
    const double a = std::abs(std::atan2(cross(tangents[i - 1], tangents[i]), dot(tangents[i - 1], tangents[i])));
    res.max_tangent_jump_rad = std::max(res.max_tangent_jump_rad, a);
  }
  res.length_m = total;

  res.status = SmoothStatus::ok;
  for (int k = 0; k < n; ++k)
    if (reversal_[static_cast<std::size_t>(k)]) {
      res.status = SmoothStatus::curvature_limited_failed;
      res.message = "the input reverses at node " + std::to_string(k) + ": no tangent-continuous blend exists there";
      res.max_curvature = kInf;
      break;
    }
  if (res.status == SmoothStatus::ok)
    for (const Piece& p : pieces)
      if (!p.pub.curvature_ok) {
        std::ostringstream os;
        os << "curvature limit not met: " << to_string(p.pub.kind) << " piece over nodes " << p.pub.first_node << ".."
           << p.pub.last_node << " reaches " << p.pub.max_curvature << " 1/m > kappa_max " << kappa_max_;
        if (p.pub.kind == PieceKind::fillet) os << " (its corner leaves room only for radius " << p.pub.radius << " m)";
        res.status = SmoothStatus::curvature_limited_failed;
        res.message = os.str();
        break;
      }
  res.pieces.reserve(pieces.size());
  for (Piece& p : pieces) res.pieces.push_back(std::move(p.pub));
  return finish();
}


}  // namespace smoother_detail

using smoother_detail::Smoother;

std::string_view to_string(SmoothStatus s) {
  switch (s) {
    case SmoothStatus::ok: return "ok";
    case SmoothStatus::curvature_limited_failed: return "curvature_limited_failed";
    case SmoothStatus::fallback_input: return "fallback_input";
    case SmoothStatus::trivial: return "trivial";
  }
  return "?";
}

std::string_view to_string(PieceKind k) {
  switch (k) {
    case PieceKind::line: return "line";
    case PieceKind::bezier: return "bezier";
    case PieceKind::fillet: return "fillet";
  }
  return "?";
}

Vec2 piece_point(const SmoothPiece& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (p.kind) {
    case PieceKind::line: return p.control[0] + (p.control[1] - p.control[0]) * u;
    case PieceKind::fillet: {
      if (u <= 0.0) return p.control[0];
      if (u >= 1.0) return p.control[2];
      const double a = p.start_angle + p.sweep * u;
      return p.center + Vec2{std::cos(a), std::sin(a)} * p.radius;
    }
    case PieceKind::bezier: return u >= 1.0 ? p.control.back() : (u <= 0.0 ? p.control.front() : detail::de_casteljau(p.control, u));
  }
  return {};
}

Vec2 piece_tangent(const SmoothPiece& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (p.kind) {
    case PieceKind::line: {
      const Vec2 d = p.control[1] - p.control[0];
      const double l = norm(d);
      return l > 0.0 ? d / l : Vec2{1.0, 0.0};
    }
    case PieceKind::fillet: {
      const double a = p.start_angle + p.sweep * u, s = p.sweep >= 0.0 ? 1.0 : -1.0;
      return Vec2{-std::sin(a), std::cos(a)} * s;
    }
    case PieceKind::bezier: return Bezier(p.control).tangent(u);
  }
  return {1.0, 0.0};
}

SmoothResult smooth_segmented_bezier(const GridMap& map, const DistanceField& field, std::span<const Vec2> grid_path,
                                     const SmoothOptions& opt) {
  validate_smooth_options(opt);
  if (grid_path.empty()) throw InvalidInput("smooth_segmented_bezier: the input path is empty");
  for (std::size_t i = 0; i < grid_path.size(); ++i)
    if (!std::isfinite(grid_path[i].x) || !std::isfinite(grid_path[i].y))
      throw InvalidInput("smooth_segmented_bezier: input point " + std::to_string(i) + " is not finite");
  Smoother s(map, field, opt);
  return s.run(grid_path);
}

}  // namespace chargenav
