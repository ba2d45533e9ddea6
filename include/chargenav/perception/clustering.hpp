#pragma once
/// Scan returns grouped into object detections (docs/perception.md, "Clustering").
///
/// The tracker's front end: the returns the static map does not explain
/// (unexplained_returns) are cut into clusters of consecutive beams
/// (cluster_returns); each cluster small enough to be an object is a Detection.
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/perception/scan.hpp"

namespace chargenav {

/// One cluster of returns: what the tracker measures.
struct Detection {
  Vec2 position{};      ///< centroid of the cluster's returns (world, m)
  double radius = 0.0;  ///< largest distance of a return from the centroid (m)
  int points = 0;       ///< number of returns
  double stamp = 0.0;   ///< time of the scan (s)
};

struct ClusterOptions {
  /// Consecutive returns farther apart than this (m) start a new cluster. 0.3 m keeps a
  /// person's two legs (or a trolley's frame) together at a few metres' range, where
  /// beams 0.5 degrees apart are ~3 cm apart on a surface, and splits objects a robot
  /// could pass between only with a hand's width to spare. > 0.
  double max_gap_m = 0.3;
  /// Clusters with fewer returns are dropped (a lone return is mostly noise). >= 1.
  int min_points = 2;
  /// Clusters whose radius exceeds this (m) are dropped: walls and shelves the map
  /// does not know are not objects to track. > 0.
  double max_radius_m = 1.5;
  /// Throws InvalidInput naming the field ("cluster.min_points: ...").
  void validate() const;
};

/// True when the beams of `scan` cover a full turn (size * |angle_increment| >= 2 pi
/// less half a beam), so its first and last beams are neighbours (cluster_returns' wraps).
bool scan_wraps(const LaserScan& scan) noexcept;

/// Consecutive-beam Euclidean clustering of `points` (in beam order, e.g. from
/// scan_points() or unexplained_returns()): a new cluster starts where the distance
/// between two consecutive points exceeds max_gap_m. With `wraps` (a 360-degree scan,
/// scan_wraps()), the last cluster joins the first when the last and first points are
/// within max_gap_m. Clusters with fewer than min_points returns or a radius above
/// max_radius_m are dropped; the others are appended to `out` after clearing it, in
/// the order of their first point (a joined wrap cluster comes first).
///
/// NB: only the distance between consecutive *points* counts: invalid beams between
/// them (no return) do not split a cluster. No allocation beyond out's capacity.
/// Throws InvalidInput for options that do not validate().
void cluster_returns(std::span<const ScanPoint> points, const ClusterOptions& opt, double stamp,
                     std::vector<Detection>& out, bool wraps = false);

/// The returns of `in` that the static map does not explain, in order, appended to
/// `out` after clearing it: those whose Euclidean distance to the nearest blocked cell
/// of `static_map` (to the closest point of the cell's square) is > tolerance_m. A
/// return inside a blocked cell, off the map or within tolerance_m of its edge is
/// explained (dropped). NB: the edge is an obstacle to the planner and the DWA
/// (SafetyOptions::outside_map_blocked), and a beam that leaves the map returns from
/// it; unexplained, those returns became standing tracks along the border (paper_moving
/// under realistic: most of the tracked discs the DWA saw).
///
/// `field` must be DistanceField::compute(static_map) (or kept exact by its update()):
/// it holds, per cell, the exact distance from the cell's centre to the nearest
/// obstacle square. NB: distance to a set is 1-Lipschitz and a point is within
/// res / sqrt(2) of its cell's centre, so the point's own distance d satisfies
/// |d - field| <= res / sqrt(2): field > tolerance + res / sqrt(2) proves
/// unexplained, field <= tolerance - res / sqrt(2) proves explained, and only the
/// points in between are decided exactly by the obstacle cells within tolerance_m of
/// them. The result equals the brute-force definition above.
/// Throws InvalidInput for a negative or non-finite tolerance, or a field whose size
/// is not the map's.
void unexplained_returns(std::span<const ScanPoint> in, const GridMap& static_map, const DistanceField& field,
                         double tolerance_m, std::vector<ScanPoint>& out);

}  // namespace chargenav
